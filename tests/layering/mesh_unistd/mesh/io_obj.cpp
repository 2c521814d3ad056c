// layering fixture: one forbidden include
#include <unistd.h>
