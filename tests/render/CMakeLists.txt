# imc_render_tests: every tests/render/*_test.cpp in one doctest binary.
# GL tests need a display: ctest runs the binary under Xvfb with Mesa's software
# renderer (llvmpipe, GL 3.3 core), so the images do not depend on the machine's GPU.
# tests/render/mesh_*_test.cpp need imc_mesh and join only once it exists.
# Golden images: IMC_UPDATE_GOLDEN=1 rewrites tests/render/golden/*.png (look at them!).
file(GLOB render_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# capture_*_test.cpp replay bundled captures through the engine: their own binary below.
set(capture_tests ${render_tests})
list(FILTER capture_tests INCLUDE REGEX "/capture_[^/]*_test\\.cpp$")
list(FILTER render_tests EXCLUDE REGEX "/capture_[^/]*_test\\.cpp$")
if(NOT TARGET imc_mesh)
  list(FILTER render_tests EXCLUDE REGEX "/mesh_[^/]*_test\\.cpp$")
endif()
if(NOT TARGET imc_replica)
  list(FILTER render_tests EXCLUDE REGEX "/scene_view_test\\.cpp$")
endif()
# tests/render/live_*_test.cpp test master/gui (the live programs' views, GUI mapping,
# joystick) and join when imc_master_gui exists.
if(NOT TARGET imc_master_gui)
  list(FILTER render_tests EXCLUDE REGEX "/live_[^/]*_test\\.cpp$")
endif()
if(render_tests AND TARGET imc_render)
  # Same as imc_test (cmake/ImcTargets.cmake) except that the command runs under Xvfb.
  add_executable(imc_render_tests ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp ${render_tests})
  target_include_directories(imc_render_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(imc_render_tests PRIVATE imc::doctest imc_render)
  if(TARGET imc_master_gui)
    target_link_libraries(imc_render_tests PRIVATE imc_master_gui)
  endif()
  target_compile_definitions(imc_render_tests PRIVATE IMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      IMC_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(imc_render_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  imc_apply_flags(imc_render_tests)
  find_program(IMC_XVFB_RUN xvfb-run)
  if(IMC_XVFB_RUN)
    add_test(NAME imc_render_tests
             COMMAND ${IMC_XVFB_RUN} -a -s "-screen 0 1600x1200x24" $<TARGET_FILE:imc_render_tests>
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    add_test(NAME imc_render_tests COMMAND imc_render_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
  set_tests_properties(imc_render_tests PROPERTIES
    ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe"
    LABELS "render;gl" TIMEOUT 300)
endif()

# imc_render_capture_tests: screenshots of bundled captures' final scenes (golden
# images), seams between their views, and the imc-replay render program itself. They
# replay through the master (replay/cli/render_command.cpp compiled in), so they exist
# only where imc-replay has its render subcommand.
if(capture_tests AND TARGET imc_render AND TARGET imc_master AND TARGET imc-replay)
  add_executable(imc_render_capture_tests ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp ${capture_tests}
                                          ${PROJECT_SOURCE_DIR}/replay/cli/render_command.cpp)
  target_include_directories(imc_render_capture_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(imc_render_capture_tests PRIVATE imc::doctest imc_render imc_replay imc_config)
  target_compile_definitions(imc_render_capture_tests PRIVATE IMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             IMC_BINARY_DIR="${CMAKE_BINARY_DIR}" IMC_REPLAY_EXE="$<TARGET_FILE:imc-replay>")
  set_target_properties(imc_render_capture_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_dependencies(imc_render_capture_tests imc-replay)
  imc_apply_flags(imc_render_capture_tests)
  find_program(IMC_XVFB_RUN xvfb-run)
  if(IMC_XVFB_RUN)
    add_test(NAME imc_render_capture_tests
             COMMAND ${IMC_XVFB_RUN} -a -s "-screen 0 1600x1200x24" $<TARGET_FILE:imc_render_capture_tests>
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    add_test(NAME imc_render_capture_tests COMMAND imc_render_capture_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
  set_tests_properties(imc_render_capture_tests PROPERTIES
    ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;GALLIUM_DRIVER=llvmpipe"
    LABELS "render;gl;replay" TIMEOUT 600)
endif()
