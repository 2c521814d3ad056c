# imc_record_tests: the formats (chunk file, capture, command log, civil time).
file(GLOB record_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(record_tests AND TARGET imc_record)
  imc_test(imc_record_tests SOURCES ${record_tests} DEPS imc_record imc::xxhash)
endif()
