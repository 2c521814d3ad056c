# imc-mesh: mesh files: info, validate, convert, remesh, hash, primitive.
if(TARGET imc_app)
  imc_glob(mesh_cli ${CMAKE_CURRENT_SOURCE_DIR})
  imc_program(imc-mesh SOURCES ${mesh_cli} DEPS imc_mesh_commands imc_app)
endif()
