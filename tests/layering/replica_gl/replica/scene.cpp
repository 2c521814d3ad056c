// layering fixture: one forbidden include
#include <GL/gl.h>
