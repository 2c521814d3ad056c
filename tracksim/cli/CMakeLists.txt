# imc-tracksim: the tracking server (scripted or recorded motion, a capture in lockstep;
# the keyboard-driven window when imc_tracksim_gui exists). Links only what it plays and
# draws: never the replica, the master or replay.
if(TARGET imc_app AND TARGET imc_tracksim_net)
  imc_glob(tracksim_cli ${CMAKE_CURRENT_SOURCE_DIR})
  imc_program(imc-tracksim SOURCES ${tracksim_cli}
              DEPS imc_tracksim imc_tracksim_net imc_record imc_app)
  # The bundled default script is compiled in, so the program needs no data files.
  set(default_track ${PROJECT_SOURCE_DIR}/tracksim/scripts/default.track)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_track})
  file(READ ${default_track} IMC_DEFAULT_TRACK_TEXT)
  configure_file(default_track.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_track.inc @ONLY)
  target_include_directories(imc-tracksim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  # --window links imc_tracksim_gui; a headless build answers --window with a clear error.
  if(TARGET imc_tracksim_gui)
    target_link_libraries(imc-tracksim PRIVATE imc_tracksim_gui)
    target_compile_definitions(imc-tracksim PRIVATE IMC_WITH_RENDER=1)
  endif()
endif()
