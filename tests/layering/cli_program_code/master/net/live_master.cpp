// layering fixture: one forbidden include
#include "master/cli/options.h"
