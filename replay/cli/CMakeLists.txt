# imc-replay: captures and command logs: record, info, chain, verify, run, fuzz, and
# run --processes / render where imc_replay_processes / imc_replay_render exist.
# CLI11 directly and plain stderr logging (no imc_app), so the core-only and mingw-w64
# builds of the determinism matrix have it too.
imc_glob(replay_cli ${CMAKE_CURRENT_SOURCE_DIR})
imc_program(imc-replay SOURCES ${replay_cli} DEPS imc_replay imc_record imc_config imc::cli11)
target_compile_definitions(imc-replay PRIVATE
  IMC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/default.toml")
if(TARGET imc_replay_processes)
  target_link_libraries(imc-replay PRIVATE imc_replay_processes)
  target_compile_definitions(imc-replay PRIVATE IMC_REPLAY_HAS_PROCESSES=1)
else()
  target_compile_definitions(imc-replay PRIVATE IMC_REPLAY_HAS_PROCESSES=0)
endif()
if(TARGET imc_replay_render)
  target_link_libraries(imc-replay PRIVATE imc_replay_render)
  target_compile_definitions(imc-replay PRIVATE IMC_REPLAY_HAS_RENDER=1)
endif()
# nats://HOST:PORT/SESSION captures (replay/cli/nats_source.h) where imc_publish exists.
if(TARGET imc_publish)
  target_link_libraries(imc-replay PRIVATE imc_publish)
  target_compile_definitions(imc-replay PRIVATE IMC_REPLAY_HAS_NATS=1)
else()
  target_compile_definitions(imc-replay PRIVATE IMC_REPLAY_HAS_NATS=0)
endif()
