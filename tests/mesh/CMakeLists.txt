# imc_mesh_tests: every tests/mesh/*_test.cpp in one doctest binary.
file(GLOB mesh_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(mesh_tests AND TARGET imc_mesh)
  imc_test(imc_mesh_tests SOURCES ${mesh_tests} DEPS imc_mesh)
endif()
