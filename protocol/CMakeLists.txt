# imc_protocol: byte formats only (pure codecs: zlib, xxHash; no sockets, no Boost).
imc_glob(protocol_sources ${CMAKE_CURRENT_SOURCE_DIR})
imc_library(imc_protocol SOURCES ${protocol_sources} PRIVATE_DEPS ZLIB::ZLIB imc::xxhash)
