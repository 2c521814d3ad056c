# imc_master_net: tracking client, broadcaster, client table (Boost.Asio).
imc_glob(master_net ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET imc_protocol_net)
  imc_library(imc_master_net SOURCES ${master_net} DEPS imc_master imc_protocol_net)
endif()
