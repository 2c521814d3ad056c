# imc_replica_gui: the replica's window (its screen and eye, drawn through imc_view).
if(TARGET imc_view)
  imc_glob(replica_gui ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_replica_gui SOURCES ${replica_gui} PUBLIC_DEPS imc_replica imc_config imc_protocol
              PRIVATE_DEPS imc_view imc_render glfw spdlog::spdlog)
endif()
