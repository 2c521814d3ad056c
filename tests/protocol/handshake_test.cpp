// Handshake: identical applications and versions are welcomed; anything else is
// rejected with a reason text both sides can log.
#include "protocol/handshake.h"

#include <doctest/doctest.h>

using namespace imc::protocol;

TEST_CASE("same application and version are welcomed with the client id") {
  const HandshakePolicy server{kApplicationId, kProtocolVersion, "imc 0.1.0", false};
  const Hello hello = make_hello({kApplicationId, kProtocolVersion, "imc 0.1.0 clang", false});
  auto answer = answer_hello(hello, server, 4);
  REQUIRE(std::holds_alternative<Welcome>(answer));
  CHECK(std::get<Welcome>(answer) == Welcome{kApplicationId, kProtocolVersion, "imc 0.1.0", 4});
  CHECK(check_welcome(std::get<Welcome>(answer), {kApplicationId, kProtocolVersion, "x", false})
            .ok());
}

TEST_CASE("bad version, other application and other build are rejected with a reason") {
  const HandshakePolicy server{kApplicationId, 1, "imc 0.1.0", false};
  auto answer = answer_hello(Hello{kApplicationId, 7, "imc 9"}, server, 1);
  REQUIRE(std::holds_alternative<Reject>(answer));
  CHECK(std::get<Reject>(answer) ==
        Reject{1, "HELLO: unsupported protocol version: expected 1, got 7"});
  CHECK(check_hello(Hello{0x41414141, 1, ""}, server).error().message() ==
        "HELLO: application_id: expected 0x00000000494d4331, got 0x0000000041414141");
  HandshakePolicy strict = server;
  strict.require_same_build = true;
  CHECK(check_hello(Hello{kApplicationId, 1, "imc 0.2.0"}, strict).error().message() ==
        "HELLO: build_id: expected 'imc 0.1.0', got 'imc 0.2.0'");
  CHECK(check_welcome(Welcome{kApplicationId, 2, "", 0}, server).error().message() ==
        "WELCOME: unsupported protocol version: expected 1, got 2");
}
