# imc_master_tests: every tests/master/*_test.cpp in one doctest binary.
file(GLOB master_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(master_tests AND TARGET imc_master)
  imc_test(imc_master_tests SOURCES ${master_tests} DEPS imc_master)
endif()
add_subdirectory(net)
add_subdirectory(gui)
