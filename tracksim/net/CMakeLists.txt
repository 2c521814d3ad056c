# imc_tracksim_net: imc-tracksim --capture's lockstep server (Boost.Asio).
imc_glob(tracksim_net ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET imc_protocol_net)
  imc_library(imc_tracksim_net SOURCES ${tracksim_net} DEPS imc_tracksim imc_record imc_protocol_net)
endif()
