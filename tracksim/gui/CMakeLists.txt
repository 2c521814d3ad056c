# imc_tracksim_gui: imc-tracksim --window, the keyboard-driven room (GLFW, render/).
if(TARGET imc_render AND TARGET imc_protocol_net)
  imc_glob(tracksim_gui ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_tracksim_gui SOURCES ${tracksim_gui} PUBLIC_DEPS imc_tracksim imc_config
              PRIVATE_DEPS imc_render imc_protocol_net PkgConfig::EPOXY glfw spdlog::spdlog)
endif()
