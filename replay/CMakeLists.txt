# imc_replay: captures, command logs, the in-process nine-instance harness, fuzzing.
imc_glob(replay_sources ${CMAKE_CURRENT_SOURCE_DIR})
if(replay_sources)
  imc_library(imc_replay SOURCES ${replay_sources} DEPS imc_master)
endif()
