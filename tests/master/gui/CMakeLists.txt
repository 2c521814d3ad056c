# imc_master_gui_tests: the GUI's commands and the real joystick's mapping (no display).
file(GLOB master_gui_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(master_gui_tests AND TARGET imc_master_gui)
  imc_test(imc_master_gui_tests SOURCES ${master_gui_tests} DEPS imc_master_gui)
endif()
