# imc_replay_render: `imc-replay render`, headless screenshots of a replayed capture's
# scene drawn as the live programs draw it (imc_view). Needs render/.
if(TARGET imc_view)
  imc_glob(replay_render ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_replay_render SOURCES ${replay_render}
              PUBLIC_DEPS imc_master imc_render imc_record imc_config imc_protocol imc_replica
              PRIVATE_DEPS imc_replay imc_view imc_mesh)
endif()
