# imc_replay_processes_tests: run --processes' parts without the programs: child
# processes (a shell), the lines the programs print, the command lines, the verdict.
file(GLOB replay_processes_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(replay_processes_tests AND TARGET imc_replay_processes)
  imc_test(imc_replay_processes_tests SOURCES ${replay_processes_tests}
           DEPS imc_replay_processes imc_protocol)
endif()
