// layering fixture: one forbidden include
#include "replay/cli/commands.h"
