# imc_protocol: byte formats only (pure codecs: base, zlib, xxHash; no sockets, no Boost).
imc_glob(protocol_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_protocol SOURCES ${protocol_sources} PUBLIC_DEPS imc_base PRIVATE_DEPS ZLIB::ZLIB imc::xxhash)
