# imc_tracksim_gui: imc-tracksim --window, the keyboard-driven room (GLFW, render/).
imc_glob(tracksim_gui ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET imc_render AND TARGET imc_protocol_net)
  imc_library(imc_tracksim_gui SOURCES ${tracksim_gui} DEPS imc_tracksim imc_render imc_protocol_net)
endif()
