// The session key's challenge-response (protocol/net/session_key.h): both sides verify
// with the same key, a wrong key or a tampered byte is refused, and key files are read
// with exact errors.
#include "protocol/net/session_key.h"

#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <string>

using namespace imc::protocol::net;

namespace {
SessionKey key_of(const std::string& hex) {
  auto k = parse_session_key(hex, "key");
  REQUIRE(k.ok());
  return *k;
}
const std::string kHexA = std::string(32, 'a') + std::string(32, '0');
const std::string kHexB = std::string(32, 'b') + std::string(32, '0');
}  // namespace

#if IMC_HAVE_SODIUM_TESTS
TEST_CASE("master and replica with the same key verify each other, in pieces or at once") {
  const SessionKey key = key_of(kHexA);
  KeyServer server(key, random_key_nonce());
  KeyClient client(key, random_key_nonce());
  const auto challenge = server.challenge();
  REQUIRE(challenge.size() == kKeyChallengeBytes);
  CHECK(looks_like_key_challenge(challenge));
  // The challenge arrives in two reads.
  CHECK(client.feed(std::span(challenge).first(5)) == KeyClient::State::waiting_challenge);
  CHECK(client.feed(std::span(challenge).subspan(5)) == KeyClient::State::answered);
  std::vector<std::uint8_t> answer = client.answer();
  REQUIRE(answer.size() == kKeyAnswerBytes);
  answer.push_back(0x42);  // the start of HELLO, in the same read
  CHECK(server.feed(std::span(answer).first(10)) == KeyServer::State::waiting);
  CHECK(server.feed(std::span(answer).subspan(10)) == KeyServer::State::verified);
  CHECK(server.rest() == std::vector<std::uint8_t>{0x42});
  std::vector<std::uint8_t> proof = server.proof();
  proof.push_back(0x07);
  CHECK(client.feed(proof) == KeyClient::State::verified);
  CHECK(client.rest() == std::vector<std::uint8_t>{0x07});
}

TEST_CASE("another key, a replayed answer or a tampered byte is refused") {
  const SessionKey a = key_of(kHexA), b = key_of(kHexB);
  KeyServer server(a, random_key_nonce());
  KeyClient intruder(b, random_key_nonce());
  REQUIRE(intruder.feed(server.challenge()) == KeyClient::State::answered);
  CHECK(server.feed(intruder.answer()) == KeyServer::State::refused);

  // An answer recorded for one challenge does not fit another (fresh nonces).
  KeyServer first(a, random_key_nonce()), second(a, random_key_nonce());
  KeyClient client(a, random_key_nonce());
  REQUIRE(client.feed(first.challenge()) == KeyClient::State::answered);
  CHECK(second.feed(client.answer()) == KeyServer::State::refused);

  KeyServer s3(a, random_key_nonce());
  KeyClient c3(a, random_key_nonce());
  REQUIRE(c3.feed(s3.challenge()) == KeyClient::State::answered);
  auto bad = c3.answer();
  bad[40] ^= 1;
  CHECK(s3.feed(bad) == KeyServer::State::refused);

  // A master with another key: its proof fails at the replica.
  KeyServer s4(b, random_key_nonce());
  KeyClient c4(a, random_key_nonce());
  REQUIRE(c4.feed(s4.challenge()) == KeyClient::State::answered);
  CHECK(s4.feed(c4.answer()) == KeyServer::State::refused);
  std::vector<std::uint8_t> fake(kKeyTagBytes, 0);
  CHECK(c4.feed(fake) == KeyClient::State::refused);
  CHECK(c4.why() == "the master's key proof does not verify (another session key?)");
}

TEST_CASE("a replica with a key meeting a master without one says so") {
  KeyClient client(key_of(kHexA), random_key_nonce());
  const std::vector<std::uint8_t> welcome_frame{0x49, 0x4d, 0x00, 0x01};
  CHECK(client.feed(welcome_frame) == KeyClient::State::refused);
  CHECK(client.why() ==
        "the master sent no key challenge (is [network] key_file set on the master?)");
}

TEST_CASE("key files: 64 hex digits and a newline, else an exact error") {
  CHECK(parse_session_key(kHexA + "\n", "k").ok());
  CHECK(parse_session_key("abc", "imc.key").error().message() ==
        "imc.key: session key: expected 64 hex digits, got 3 characters");
  CHECK(parse_session_key(std::string(64, 'x'), "imc.key").error().message() ==
        "imc.key: session key: expected 64 hex digits, got other characters");
  CHECK(load_session_key("/nonexistent/imc.key").error().message() ==
        "/nonexistent/imc.key: cannot read the key file");
  const std::string hex = new_session_key_hex();
  CHECK(hex.size() == 64);
  CHECK(parse_session_key(hex, "new").ok());
  CHECK(new_session_key_hex() != hex);
}
#else
TEST_CASE("without libsodium a key file is refused with a message") {
  CHECK(parse_session_key(kHexA, "imc.key").error().message() ==
        "imc.key: this build has no libsodium (libsodium-dev): no session key");
}
#endif
