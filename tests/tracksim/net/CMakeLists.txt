# imc_tracksim_net_tests: the real imc-tracksim over loopback (127.0.0.1, ephemeral
# ports only): the tracking server playing a script, the headless program and --window
# (a display only under xvfb-run).
file(GLOB tracksim_net_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(tracksim_net_tests AND TARGET imc_tracksim_net AND TARGET imc-tracksim)
  imc_test(imc_tracksim_net_tests SOURCES ${tracksim_net_tests} DEPS imc_tracksim_net imc_tracksim)
  set_tests_properties(imc_tracksim_net_tests PROPERTIES TIMEOUT 60)
  add_dependencies(imc_tracksim_net_tests imc-tracksim)
  target_compile_definitions(imc_tracksim_net_tests PRIVATE IMC_TRACKSIM_PATH="$<TARGET_FILE:imc-tracksim>")
endif()
