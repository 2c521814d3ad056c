# imc-tracksim: the tracking server (scripted or recorded motion; a window with render/).
imc_glob(tracksim_cli ${CMAKE_CURRENT_SOURCE_DIR})
# The keyboard-driven window (tracksim_window.cpp) joins only when render/ is built.
if(NOT TARGET imc_render)
  list(FILTER tracksim_cli EXCLUDE REGEX "/tracksim_window\\.cpp$")
endif()
if(tracksim_cli AND TARGET imc_app AND TARGET imc_protocol_net)
  imc_program(imc-tracksim SOURCES ${tracksim_cli} DEPS imc_protocol_net imc_app)
  # The bundled default script is compiled in, so the program needs no data files.
  set(default_track ${PROJECT_SOURCE_DIR}/protocol/scripts/default.track)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_track})
  file(READ ${default_track} IMC_DEFAULT_TRACK_TEXT)
  configure_file(default_track.inc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_track.inc @ONLY)
  target_include_directories(imc-tracksim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  # --window links imc_render; a headless build answers --window with a clear error.
  if(TARGET imc_render)
    target_link_libraries(imc-tracksim PRIVATE imc_render)
    target_compile_definitions(imc-tracksim PRIVATE IMC_WITH_RENDER=1)
  endif()
  target_link_libraries(imc-tracksim PRIVATE imc_record)
  target_compile_definitions(imc-tracksim PRIVATE IMC_WITH_REPLAY=1)
endif()
