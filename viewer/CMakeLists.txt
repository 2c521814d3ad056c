# imc_viewer: imc-viewer's desktop window (docs/nats.md): one window, a free camera,
# the Scene drawn as the live programs draw it (view/ SceneDrawer). With GL only.
if(TARGET imc_view)
  imc_glob(viewer_sources ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_viewer SOURCES ${viewer_sources} PUBLIC_DEPS imc_replica imc_config imc_base
              PRIVATE_DEPS imc_view imc_render glfw spdlog::spdlog)
endif()
