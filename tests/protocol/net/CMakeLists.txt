# imc_protocol_net_tests: the Boost.Asio transport and the tracking server over loopback
# (127.0.0.1, ephemeral ports only).
file(GLOB protocol_net_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(protocol_net_tests AND TARGET imc_protocol_net)
  imc_test(imc_protocol_net_tests SOURCES ${protocol_net_tests} DEPS imc_protocol_net)
  set_tests_properties(imc_protocol_net_tests PROPERTIES TIMEOUT 60)
  if(IMC_HAVE_SODIUM)
    target_compile_definitions(imc_protocol_net_tests PRIVATE IMC_HAVE_SODIUM_TESTS=1)
  endif()
endif()
