// layering fixture: one forbidden include
#include "tests/render/gl_fixture.h"
