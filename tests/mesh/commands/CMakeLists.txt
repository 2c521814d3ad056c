# imc_mesh_commands_tests: imc-mesh's subcommands on the bundled test meshes.
file(GLOB mesh_commands_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(mesh_commands_tests AND TARGET imc_mesh_commands)
  imc_test(imc_mesh_commands_tests SOURCES ${mesh_commands_tests} DEPS imc_mesh_commands)
endif()
