// layering fixture: one forbidden include
#include <thread>
