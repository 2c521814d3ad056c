# imc-tracksim: the tracking server (scripted or recorded motion; a window with render/).
imc_glob(tracksim_cli ${CMAKE_CURRENT_SOURCE_DIR})
if(tracksim_cli AND TARGET imc_app AND TARGET imc_protocol_net)
  imc_program(imc-tracksim SOURCES ${tracksim_cli} DEPS imc_protocol_net imc_app)
  # The bundled default script is compiled in, so the program needs no data files.
  set(default_track ${PROJECT_SOURCE_DIR}/protocol/scripts/default.track)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_track})
  file(READ ${default_track} IMC_DEFAULT_TRACK_TEXT)
  configure_file(default_track.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_track.inc @ONLY)
  target_include_directories(imc-tracksim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  # The keyboard-driven window mode (render issue) will link imc_render here and define
  # IMC_WITH_RENDER=1; until it exists the headless server does not depend on render/.
endif()
