// Compile probe: imc_replica does not link the master, so the master's headers are not there
#include "master/master_core.h"
