# imc-replay: captures and command logs: record, info, chain, verify, run, fuzz.
# CLI11 directly and plain stderr logging (no imc_app), so the core-only and mingw-w64
# builds of the determinism matrix have it too. run / fuzz need the engine (imc_master).
imc_glob(replay_cli ${CMAKE_CURRENT_SOURCE_DIR})
if(NOT TARGET imc_master)
  list(FILTER replay_cli EXCLUDE REGEX "/(engine_commands|process_run)\\.cpp$")
endif()
if(WIN32)  # run --processes forks the programs (POSIX)
  list(FILTER replay_cli EXCLUDE REGEX "/process_run\\.cpp$")
endif()
# render (headless screenshots) needs the engine and render/ (through imc_master_gui,
# which maps the Scene to what the live programs draw); headless, core-only and mingw
# builds have neither and build imc-replay without the subcommand.
if(NOT TARGET imc_master_gui)
  list(FILTER replay_cli EXCLUDE REGEX "/render_command\\.cpp$")
endif()
if(replay_cli AND TARGET imc_replay)
  imc_program(imc-replay SOURCES ${replay_cli} DEPS imc_replay imc_config imc::cli11)
  target_compile_definitions(imc-replay PRIVATE
    IMC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/default.toml")
  if(TARGET imc_master_gui)
    target_link_libraries(imc-replay PRIVATE imc_master_gui)
    target_compile_definitions(imc-replay PRIVATE IMC_REPLAY_HAS_RENDER=1)
  endif()
endif()
