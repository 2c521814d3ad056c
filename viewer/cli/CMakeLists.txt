# imc-viewer: a desktop window following a session on NATS JetStream (docs/nats.md),
# where imc_viewer (GL) and imc_publish (libnats) both exist.
if(TARGET imc_app AND TARGET imc_viewer AND TARGET imc_publish)
  imc_glob(viewer_cli ${CMAKE_CURRENT_SOURCE_DIR})
  imc_program(imc-viewer SOURCES ${viewer_cli} DEPS imc_viewer imc_publish imc_app spdlog::spdlog)
endif()
