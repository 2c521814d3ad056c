// layering fixture: one forbidden include
#include "master/gui/master_window.h"
