# imc_base: the bottom layer every component may use: the one error type (Result,
# Status), deterministic math, the seeded RNG and JSON string escaping. No
# dependencies, no I/O.
imc_glob(base_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_base SOURCES ${base_sources})
