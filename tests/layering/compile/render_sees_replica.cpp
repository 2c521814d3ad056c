// Compile probe: render draws plain values; the Scene is not among its dependencies
#include "replica/scene.h"
