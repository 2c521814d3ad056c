# imc_master_gui: the master's window with its ImGui GUI and audio cues, the GUI's
# commands, the real joystick through GLFW. Needs render/ (through imc_view).
imc_glob(master_gui ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET imc_view)
  imc_library(imc_master_gui SOURCES ${master_gui} DEPS imc_master imc_view imc_render)
endif()
