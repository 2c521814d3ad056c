# imc_replay_processes: `imc-replay run --processes`, the nine-instance proof through the
# real programs over loopback. POSIX only (fork, exec, pipes, PR_SET_PDEATHSIG).
if(NOT WIN32)
  imc_glob(replay_processes ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_replay_processes SOURCES ${replay_processes}
              PUBLIC_DEPS imc_record imc_base
              PRIVATE_DEPS imc_replay imc_master imc_config imc_protocol)
  target_compile_definitions(imc_replay_processes PRIVATE
    IMC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/default.toml")
endif()
