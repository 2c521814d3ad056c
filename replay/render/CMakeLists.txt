# imc_replay_render: `imc-replay render`, headless screenshots of a replayed capture's
# scene drawn as the live programs draw it (imc_view). Needs render/.
imc_glob(replay_render ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET imc_view)
  imc_library(imc_replay_render SOURCES ${replay_render}
              DEPS imc_replay imc_master imc_view imc_render imc_record imc_room imc_config)
endif()
