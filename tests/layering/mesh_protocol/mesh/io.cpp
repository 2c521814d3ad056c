// layering fixture: one forbidden include
#include "protocol/frame.h"
