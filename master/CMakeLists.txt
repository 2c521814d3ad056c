# imc_master: input-to-command logic, tools, command log (pure, deterministic given input).
# imc_master_net: tracking client, broadcaster, snapshot service (Boost.Asio).
# The programs imc-master / imc-replica live in master/cli and replica/cli.
imc_glob(master_sources ${CMAKE_CURRENT_SOURCE_DIR})
if(master_sources)
  imc_library(imc_master SOURCES ${master_sources} DEPS imc_replica imc_room imc_record)
endif()

imc_glob(master_net ${CMAKE_CURRENT_SOURCE_DIR}/net)
if(master_net AND TARGET imc_protocol_net AND TARGET imc_master)
  imc_library(imc_master_net SOURCES ${master_net} DEPS imc_master imc_protocol_net)
endif()
