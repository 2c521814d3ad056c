#include "base/error.h"
#include "mesh/mesh.h"
