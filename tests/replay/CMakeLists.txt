# imc_replay_tests: every tests/replay/*_test.cpp in one doctest binary.
file(GLOB replay_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(replay_tests AND TARGET imc_replay)
  imc_test(imc_replay_tests SOURCES ${replay_tests} DEPS imc_replay)
endif()
