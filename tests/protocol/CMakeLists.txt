# imc_protocol_tests: every tests/protocol/*_test.cpp in one doctest binary.
file(GLOB protocol_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER protocol_tests EXCLUDE REGEX "/net_[^/]*_test\\.cpp$")
if(protocol_tests AND TARGET imc_protocol)
  imc_test(imc_protocol_tests SOURCES ${protocol_tests} DEPS imc_protocol)
endif()

# imc_protocol_net_tests: tests/protocol/net_*_test.cpp, the Boost.Asio transport and
# imc-tracksim over loopback (127.0.0.1, ephemeral ports only).
file(GLOB protocol_net_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/net_*_test.cpp)
if(protocol_net_tests AND TARGET imc_protocol_net)
  imc_test(imc_protocol_net_tests SOURCES ${protocol_net_tests} DEPS imc_protocol_net)
  set_tests_properties(imc_protocol_net_tests PROPERTIES TIMEOUT 60)
  if(TARGET imc-tracksim)
    # The process test starts the real program on a free port.
    add_dependencies(imc_protocol_net_tests imc-tracksim)
    target_compile_definitions(imc_protocol_net_tests PRIVATE IMC_TRACKSIM_PATH="$<TARGET_FILE:imc-tracksim>")
  endif()
endif()
