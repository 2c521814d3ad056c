// layering fixture: one forbidden include
#include "imc/version.h"
