# imc_replay: captures, command logs, the in-process nine-instance harness, fuzzing.
# Pure (no Boost, spdlog or sockets) so the mingw-w64 core-only build has it too.
# The formats need only protocol/ and mesh/; the sources that drive the engine
# (master_replay, harness, scene_diff) join when imc_master exists.
imc_glob(replay_sources ${CMAKE_CURRENT_SOURCE_DIR})
set(replay_engine_regex "/(master_replay|harness|scene_diff)\\.cpp$")
set(replay_deps imc_protocol imc_mesh ZLIB::ZLIB imc::xxhash)
if(TARGET imc_master)
  list(APPEND replay_deps imc_master imc_replica)
else()
  list(FILTER replay_sources EXCLUDE REGEX "${replay_engine_regex}")
endif()
if(replay_sources)
  imc_library(imc_replay SOURCES ${replay_sources} DEPS ${replay_deps})
  if(TARGET imc_master)
    target_compile_definitions(imc_replay PUBLIC IMC_REPLAY_HAS_MASTER=1)
  endif()
endif()
