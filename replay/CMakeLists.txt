# imc_replay: captures, command logs, the in-process nine-instance harness, fuzzing.
# Pure (no Boost, spdlog or sockets) so the mingw-w64 core-only build has it too.
# Links the engine libraries that exist, so the formats build before the engine does.
imc_glob(replay_sources ${CMAKE_CURRENT_SOURCE_DIR})
if(replay_sources)
  set(replay_deps imc_protocol imc_mesh ZLIB::ZLIB imc::xxhash)
  foreach(engine imc_replica imc_master)
    if(TARGET ${engine})
      list(APPEND replay_deps ${engine})
    endif()
  endforeach()
  imc_library(imc_replay SOURCES ${replay_sources} DEPS ${replay_deps})
  if(TARGET imc_master)
    target_compile_definitions(imc_replay PUBLIC IMC_REPLAY_HAS_MASTER=1)
  endif()
endif()
