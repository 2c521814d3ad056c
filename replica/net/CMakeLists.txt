# imc_replica_net: the replica's session with the master (ReplicaLink, Boost.Asio).
if(TARGET imc_protocol_net)
  imc_glob(replica_net ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_replica_net SOURCES ${replica_net} PUBLIC_DEPS imc_replica imc_protocol imc_protocol_net
              PRIVATE_DEPS spdlog::spdlog)
endif()
