# imc_master_net: tracking client, broadcaster, client table and the running master
# (LiveMaster), over Boost.Asio.
if(TARGET imc_protocol_net)
  imc_glob(master_net ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_master_net SOURCES ${master_net}
              PUBLIC_DEPS imc_master imc_record imc_protocol_net imc_protocol
              PRIVATE_DEPS spdlog::spdlog)
endif()
