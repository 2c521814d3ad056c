# imc_protocol_tests: every tests/protocol/*_test.cpp in one doctest binary.
file(GLOB protocol_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(protocol_tests AND TARGET imc_protocol)
  imc_test(imc_protocol_tests SOURCES ${protocol_tests} DEPS imc_protocol imc::xxhash)
endif()
add_subdirectory(net)
