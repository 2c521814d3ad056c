# imc_replica_net_tests: what imc-replica reports of its session (no sockets).
file(GLOB replica_net_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(replica_net_tests AND TARGET imc_replica_net)
  imc_test(imc_replica_net_tests SOURCES ${replica_net_tests} DEPS imc_replica_net)
endif()
