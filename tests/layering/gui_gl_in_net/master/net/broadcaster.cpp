// layering fixture: one forbidden include
#include <GLFW/glfw3.h>
