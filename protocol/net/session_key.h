// The session key (issue 16): with `[network] key_file` set, master and replica prove to
// each other that they hold the same 32-byte key before any frame flows on their TCP
// link, by a challenge-response with fresh nonces and libsodium's crypto_auth
// (HMAC-SHA-512-256); no hand-rolled cryptography. On the stream, before HELLO:
//   master -> replica   "IMCKEY1\n" + nonce_m (32 bytes)                       40 bytes
//   replica -> master   nonce_r (32) + crypto_auth("IMC replica" nonce_m nonce_r)  64 bytes
//   master -> replica   crypto_auth("IMC master" nonce_r nonce_m)               32 bytes
// then HELLO / WELCOME as without a key. A peer whose tag does not verify is refused and
// its connection closed; neither side sends a frame of the session before the exchange
// has verified. The key file holds the key as 64 hex digits (docs/network_lab.md:
// making and giving it to the nine machines). The UDP sync buffer is not covered.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"

namespace imc::protocol::net {

inline constexpr std::size_t kSessionKeyBytes = 32;
inline constexpr std::size_t kKeyNonceBytes = 32;
inline constexpr std::size_t kKeyTagBytes = 32;
inline constexpr std::string_view kKeyMagic = "IMCKEY1\n";
inline constexpr std::size_t kKeyChallengeBytes = 8 + kKeyNonceBytes;          // 40
inline constexpr std::size_t kKeyAnswerBytes = kKeyNonceBytes + kKeyTagBytes;  // 64

using SessionKey = std::array<std::uint8_t, kSessionKeyBytes>;
using KeyNonce = std::array<std::uint8_t, kKeyNonceBytes>;

// Reads a key file: 64 hex digits, optionally followed by whitespace.
base::Result<SessionKey> load_session_key(const std::string& path);
// The same from the file's text (`name` for the error's context).
base::Result<SessionKey> parse_session_key(std::string_view text, const std::string& name);
// 64 hex digits of a new random key (imc-master --make-key-file).
std::string new_session_key_hex();
KeyNonce random_key_nonce();

// The master's side of one connection. start() gives the challenge to send; feed()
// takes what the replica sent until the answer is complete.
class KeyServer {
 public:
  KeyServer(const SessionKey& key, const KeyNonce& nonce) : key_(key), nonce_(nonce) {}
  std::vector<std::uint8_t> challenge() const;
  enum class State : std::uint8_t { waiting, verified, refused };
  // Consumes bytes of the answer; once verified, `proof` holds the 32 bytes to send and
  // `rest` whatever came after the answer (the start of HELLO).
  State feed(std::span<const std::uint8_t> bytes);
  const std::vector<std::uint8_t>& proof() const { return proof_; }
  const std::vector<std::uint8_t>& rest() const { return rest_; }

 private:
  SessionKey key_;
  KeyNonce nonce_;
  std::vector<std::uint8_t> got_, proof_, rest_;
  State state_ = State::waiting;
};

// The replica's side: feed() what the master sent; answer() once the challenge is in;
// verified once the master's proof checks.
class KeyClient {
 public:
  KeyClient(const SessionKey& key, const KeyNonce& nonce) : key_(key), nonce_(nonce) {}
  enum class State : std::uint8_t { waiting_challenge, answered, verified, refused };
  // After each feed: answered -> send answer() (once); verified -> rest() came after the
  // proof (the start of WELCOME); refused -> why().
  State feed(std::span<const std::uint8_t> bytes);
  const std::vector<std::uint8_t>& answer() const { return answer_; }
  const std::vector<std::uint8_t>& rest() const { return rest_; }
  const std::string& why() const { return why_; }

 private:
  SessionKey key_;
  KeyNonce nonce_;
  KeyNonce server_nonce_{};
  std::vector<std::uint8_t> got_, answer_, rest_;
  std::string why_;
  State state_ = State::waiting_challenge;
};

// Whether bytes from the master begin like a key challenge (a replica without a key
// tells its user that the master wants one).
bool looks_like_key_challenge(std::span<const std::uint8_t> bytes);

}  // namespace imc::protocol::net
