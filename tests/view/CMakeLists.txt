# imc_view_tests: the Scene as the live programs draw it (GL under Xvfb).
file(GLOB view_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(view_tests AND TARGET imc_view)
  imc_test(imc_view_tests SOURCES ${view_tests} DEPS imc_view imc_room imc::stb XVFB LABELS "render;gl")
  set_tests_properties(imc_view_tests PROPERTIES TIMEOUT 300)
endif()
