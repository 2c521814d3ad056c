# imc_tracksim_net: imc-tracksim's servers (Boost.Asio): a motion by time, a capture in lockstep,
# the motion as DTrack datagrams.
if(TARGET imc_protocol_net)
  imc_glob(tracksim_net ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_tracksim_net SOURCES ${tracksim_net} PUBLIC_DEPS imc_tracksim imc_record imc_protocol_net
              PRIVATE_DEPS spdlog::spdlog)
endif()
