// layering fixture: one forbidden include
#include <CLI/CLI.hpp>
