// layering fixture: one forbidden include
#include <spdlog/spdlog.h>
