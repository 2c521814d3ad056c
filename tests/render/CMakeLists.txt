# imc_render_tests: every tests/render/*_test.cpp in one doctest binary.
file(GLOB render_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(render_tests AND TARGET imc_render)
  imc_test(imc_render_tests SOURCES ${render_tests} DEPS imc_render)
endif()
