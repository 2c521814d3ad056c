# imc_master_gui: the master's window with its ImGui GUI and audio cues, the GUI's
# commands, the real joystick through GLFW. Needs render/ (through imc_view).
if(TARGET imc_view)
  imc_glob(master_gui ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_master_gui SOURCES ${master_gui}
              PUBLIC_DEPS imc_master imc_render imc_config imc_protocol imc_replica
              PRIVATE_DEPS imc_view PkgConfig::EPOXY PkgConfig::IMGUI glfw)
endif()
