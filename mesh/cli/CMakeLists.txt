# imc-mesh: mesh files: info, validate, convert, remesh, hash.
imc_glob(mesh_cli ${CMAKE_CURRENT_SOURCE_DIR})
if(mesh_cli AND TARGET imc_app AND TARGET imc_mesh)
  imc_program(imc-mesh SOURCES ${mesh_cli} DEPS imc_mesh imc_record imc_app)
endif()
