# imc_master_net_tests: master/net in one process over loopback (fast; no programs).
file(GLOB master_net_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(master_net_tests AND TARGET imc_master_net)
  imc_test(imc_master_net_tests SOURCES ${master_net_tests} DEPS imc_master_net)
endif()
