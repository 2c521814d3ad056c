# imc-replica: one screen and eye: receive, validate, apply (ReplicaCore), status back to
# the master. Headless in this build (the GL view joins when it reads the Scene itself).
imc_glob(replica_cli ${CMAKE_CURRENT_SOURCE_DIR})
if(replica_cli AND TARGET imc_app AND TARGET imc_replica AND TARGET imc_protocol_net)
  imc_program(imc-replica SOURCES ${replica_cli} DEPS imc_replica imc_protocol_net imc_app)
endif()
