// layering fixture: one forbidden include
#include "render/view.h"
