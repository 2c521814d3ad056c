// Compile probe: control: a library's own headers and its dependencies' are there
#include "replica/scene.h"
