# imc_render: GLFW + OpenGL 3.3 views, mesh drawing, environment, offscreen rendering,
# OpenAL Soft audio. Draws plain values (render/view_state.h) and meshes; never sees
# the Scene (view/ reads it) or a socket. Not built when headless.
if(NOT IMC_HEADLESS)
  imc_glob(render_sources ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_render SOURCES ${render_sources}
              PUBLIC_DEPS imc_mesh imc_room imc_config imc::glm
              PRIVATE_DEPS glfw PkgConfig::EPOXY PkgConfig::IMGUI OpenAL::OpenAL imc::stb
                           spdlog::spdlog)
endif()
