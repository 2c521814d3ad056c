// Compile probe: imc_replay links the master PRIVATE: its users do not get master/
#include "master/master_core.h"
