# imc_replay_render_tests: screenshots of bundled captures' final scenes (golden images
# in golden/), seams between their views, and the imc-replay render program itself
# (GL under Xvfb). IMC_UPDATE_GOLDEN=1 rewrites the golden images (look at them!).
file(GLOB replay_render_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(replay_render_tests AND TARGET imc_replay_render AND TARGET imc-replay)
  imc_test(imc_replay_render_tests SOURCES ${replay_render_tests} DEPS imc_replay_render imc_view
           XVFB LABELS "render;gl;replay")
  target_compile_definitions(imc_replay_render_tests PRIVATE IMC_REPLAY_EXE="$<TARGET_FILE:imc-replay>")
  add_dependencies(imc_replay_render_tests imc-replay)
  set_tests_properties(imc_replay_render_tests PROPERTIES TIMEOUT 600)
endif()
