// layering fixture: one forbidden include
#include "master/master_core.h"
