# imc_protocol_net: the Boost.Asio transport beside the codecs (TCP, UDP, the tracking
# server side).
if(IMC_HAVE_BOOST)
  imc_glob(protocol_net ${CMAKE_CURRENT_SOURCE_DIR})
  imc_library(imc_protocol_net SOURCES ${protocol_net} PUBLIC_DEPS imc_protocol Boost::boost
              PRIVATE_DEPS Threads::Threads spdlog::spdlog)
  if(IMC_HAVE_SODIUM)
    target_link_libraries(imc_protocol_net PRIVATE PkgConfig::SODIUM)
    target_compile_definitions(imc_protocol_net PRIVATE IMC_HAVE_SODIUM=1)
  endif()
endif()
