# imc-replica: one screen and eye: receive, validate, apply, status back to the master
# (imc_replica_net), and its view in a window when imc_replica_gui exists.
if(TARGET imc_app AND TARGET imc_replica_net)
  imc_glob(replica_cli ${CMAKE_CURRENT_SOURCE_DIR})
  imc_program(imc-replica SOURCES ${replica_cli}
              DEPS imc_replica imc_replica_net imc_app spdlog::spdlog)
  if(TARGET imc_replica_gui)
    target_link_libraries(imc-replica PRIVATE imc_replica_gui)
    target_compile_definitions(imc-replica PRIVATE IMC_WITH_GL=1)
  else()
    target_compile_definitions(imc-replica PRIVATE IMC_WITH_GL=0)
  endif()
  if(TARGET imc_publish)
    target_link_libraries(imc-replica PRIVATE imc_publish)
    target_compile_definitions(imc-replica PRIVATE IMC_WITH_NATS=1)
  else()
    target_compile_definitions(imc-replica PRIVATE IMC_WITH_NATS=0)
  endif()
endif()
