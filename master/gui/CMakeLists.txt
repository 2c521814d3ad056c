# imc_master_gui: what the live programs put on screen around the Scene (the mesh and
# view values each frame, the master's window with its ImGui GUI and audio cues, the
# real joystick through GLFW). GL/ImGui are allowed here (DESIGN.md §2 layering).
# Built only with render (not IMC_HEADLESS).
imc_glob(master_gui ${CMAKE_CURRENT_SOURCE_DIR})
if(master_gui AND TARGET imc_render AND TARGET imc_master AND TARGET imc_mesh)
  imc_library(imc_master_gui SOURCES ${master_gui} DEPS imc_master imc_render)
endif()
