# imc_tracksim: imc-tracksim's motion: scripts (docs/tracksim_script.md), recordings and
# the keyboard drive, evaluated into tracking frames. Pure (no sockets, no clock).
imc_glob(tracksim_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_tracksim SOURCES ${tracksim_sources} PUBLIC_DEPS imc_protocol)
