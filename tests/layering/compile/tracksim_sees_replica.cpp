// Compile probe: imc-tracksim's layer never sees a replica
#include "replica/scene.h"
