# imc_replica_net: the replica's session with the master (ReplicaLink, Boost.Asio).
imc_glob(replica_net ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET imc_protocol_net)
  imc_library(imc_replica_net SOURCES ${replica_net} DEPS imc_replica imc_protocol_net)
endif()
