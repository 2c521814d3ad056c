# imc_replica_tests: every tests/replica/*_test.cpp in one doctest binary.
file(GLOB replica_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(replica_tests AND TARGET imc_replica)
  imc_test(imc_replica_tests SOURCES ${replica_tests} DEPS imc_replica)
endif()
add_subdirectory(net)
add_subdirectory(gui)
