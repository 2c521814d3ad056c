// layering fixture: one forbidden include
#include "replay/harness.h"
