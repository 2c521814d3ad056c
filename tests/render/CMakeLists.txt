# imc_render_tests: every tests/render/*_test.cpp in one doctest binary.
# GL tests need a display: ctest runs the binary under Xvfb with Mesa's software
# renderer (llvmpipe, GL 3.3 core), so the images do not depend on the machine's GPU.
# Golden images: IMC_UPDATE_GOLDEN=1 rewrites tests/render/golden/*.png (look at them!).
file(GLOB render_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(render_tests AND TARGET imc_render)
  imc_test(imc_render_tests SOURCES ${render_tests} DEPS imc_render imc::stb PkgConfig::IMGUI XVFB LABELS "render;gl")
  set_tests_properties(imc_render_tests PROPERTIES TIMEOUT 300)
endif()
