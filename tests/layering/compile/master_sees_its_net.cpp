// Compile probe: master/ does not expose master/net/ (a sub-folder is a target of its own)
#include "master/net/broadcaster.h"
