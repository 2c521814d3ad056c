# imc_tracksim_net: imc-tracksim --capture's lockstep server and the --dtrack sender (Boost.Asio).
if(TARGET imc_protocol_net)
  imc_glob(tracksim_net ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_tracksim_net SOURCES ${tracksim_net} PUBLIC_DEPS imc_tracksim imc_record imc_protocol_net
              PRIVATE_DEPS spdlog::spdlog)
endif()
