# imc-replica: one screen and eye: receive, validate, apply (ReplicaCore), status back to
# the master, and (built with GL, without --headless) its view in a window
# (replica_window.cpp, through imc_master_gui / imc_render).
imc_glob(replica_cli ${CMAKE_CURRENT_SOURCE_DIR})
if(replica_cli AND TARGET imc_app AND TARGET imc_replica AND TARGET imc_protocol_net)
  if(TARGET imc_master_gui)
    imc_program(imc-replica SOURCES ${replica_cli} DEPS imc_replica imc_protocol_net imc_app imc_master_gui)
    target_compile_definitions(imc-replica PRIVATE IMC_WITH_GL=1)
  else()
    list(FILTER replica_cli EXCLUDE REGEX "/replica_window\\.cpp$")
    imc_program(imc-replica SOURCES ${replica_cli} DEPS imc_replica imc_protocol_net imc_app)
    target_compile_definitions(imc-replica PRIVATE IMC_WITH_GL=0)
  endif()
endif()
