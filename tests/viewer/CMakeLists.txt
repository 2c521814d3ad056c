# imc_viewer_tests: imc-viewer's free camera (pure math; no window is opened).
file(GLOB viewer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(viewer_tests AND TARGET imc_viewer)
  imc_test(imc_viewer_tests SOURCES ${viewer_tests} DEPS imc_viewer)
endif()
