# imc_base_tests: every tests/base/*_test.cpp in one doctest binary.
file(GLOB base_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(base_tests AND TARGET imc_base)
  imc_test(imc_base_tests SOURCES ${base_tests} DEPS imc_base)
endif()
