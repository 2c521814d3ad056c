# imc_tracksim_tests: scripts, recordings, the keyboard drive.
file(GLOB tracksim_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(tracksim_tests AND TARGET imc_tracksim)
  imc_test(imc_tracksim_tests SOURCES ${tracksim_tests} DEPS imc_tracksim)
endif()
add_subdirectory(net)
add_subdirectory(gui)
