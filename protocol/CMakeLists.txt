# imc_protocol: byte formats only (pure codecs: base, zlib, xxHash; no sockets, no Boost).
# imc_protocol_net: the Boost.Asio transport beside them (protocol/net/).
imc_glob(protocol_sources ${CMAKE_CURRENT_SOURCE_DIR})
if(protocol_sources)
  imc_library(imc_protocol SOURCES ${protocol_sources} DEPS imc_base ZLIB::ZLIB imc::xxhash)
endif()

imc_glob(protocol_net ${CMAKE_CURRENT_SOURCE_DIR}/net)
if(protocol_net AND IMC_HAVE_BOOST AND TARGET imc_protocol)
  imc_library(imc_protocol_net SOURCES ${protocol_net}
              DEPS imc_protocol Boost::boost Threads::Threads spdlog::spdlog)
endif()

