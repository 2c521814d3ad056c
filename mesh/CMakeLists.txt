# imc_mesh: the half-edge mesh and everything on it. base, GLM and xxHash only (DESIGN.md §2).
imc_glob(mesh_sources ${CMAKE_CURRENT_SOURCE_DIR})
if(mesh_sources)
  imc_library(imc_mesh SOURCES ${mesh_sources} DEPS imc_base imc::glm imc::xxhash)
endif()

