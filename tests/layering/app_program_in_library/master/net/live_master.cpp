// layering fixture: one forbidden include
#include "app/program.h"
