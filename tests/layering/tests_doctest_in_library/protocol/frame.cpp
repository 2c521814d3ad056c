// layering fixture: one forbidden include
#include <doctest/doctest.h>
