// layering fixture: one forbidden include
#include <vector>
