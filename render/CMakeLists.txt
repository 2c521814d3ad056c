# imc_render: GLFW + OpenGL 3.3 views, mesh drawing, environment, offscreen rendering,
# OpenAL Soft audio. Reads a Scene; never touches sockets. Not built when headless.
# render/mesh_*.cpp read imc::mesh::Mesh; they join only once imc_mesh exists, so the
# mesh-independent parts (projection, GL, environment, audio) build without it.
if(NOT IMC_HEADLESS)
  imc_glob(render_sources ${CMAKE_CURRENT_SOURCE_DIR})
  set(render_deps imc_config imc_room imc::glm glfw PkgConfig::EPOXY PkgConfig::IMGUI OpenAL::OpenAL imc::stb)
  if(TARGET imc_mesh)
    list(APPEND render_deps imc_mesh)
  else()
    list(FILTER render_sources EXCLUDE REGEX "/mesh_[^/]*\\.cpp$")
  endif()
  if(render_sources)
    # render/scene_view.cpp reads the Scene (read-only); it joins with imc_replica.
    if(TARGET imc_replica)
      list(APPEND render_deps imc_replica)
    else()
      list(FILTER render_sources EXCLUDE REGEX "/scene_view\\.cpp$")
    endif()
    if(TARGET spdlog::spdlog)
      list(APPEND render_deps spdlog::spdlog)
    endif()
    imc_library(imc_render SOURCES ${render_sources} DEPS ${render_deps})
  endif()
endif()
