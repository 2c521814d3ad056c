// layering fixture: one forbidden include
#include "master/net/broadcaster.h"
