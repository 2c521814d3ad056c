// layering fixture: one forbidden include
#include "replica/scene.h"
