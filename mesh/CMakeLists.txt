# imc_mesh: the half-edge mesh and everything on it. base, GLM and xxHash only (DESIGN.md §2).
imc_glob(mesh_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_mesh SOURCES ${mesh_sources} PUBLIC_DEPS imc_base imc::glm PRIVATE_DEPS imc::xxhash)
