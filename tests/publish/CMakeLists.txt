# imc_publish_tests: the session log's names and URLs, the publisher's bounded backlog
# without a server, and publisher -> stream -> follower against a nats-server -js the
# test starts itself (loopback, a free port, a temporary store; skipped without one).
file(GLOB publish_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(publish_tests AND TARGET imc_publish)
  find_program(IMC_NATS_SERVER nats-server)
  imc_test(imc_publish_tests SOURCES ${publish_tests} DEPS imc_publish imc_replica)
  target_compile_definitions(imc_publish_tests PRIVATE IMC_NATS_SERVER="${IMC_NATS_SERVER}")
  set_tests_properties(imc_publish_tests PROPERTIES LABELS nats TIMEOUT 120)
endif()
