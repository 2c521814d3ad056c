# imc_tracksim_gui_tests: imc-tracksim --window's option values (no display needed).
file(GLOB tracksim_gui_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(tracksim_gui_tests AND TARGET imc_tracksim_gui)
  imc_test(imc_tracksim_gui_tests SOURCES ${tracksim_gui_tests} DEPS imc_tracksim_gui)
endif()
