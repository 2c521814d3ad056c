#include "protocol/net/session_key.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#if IMC_HAVE_SODIUM
#include <sodium.h>
#endif

#if IMC_HAVE_SODIUM
namespace imc::protocol::net {

namespace {

void ensure_sodium() {
  static const bool ready = sodium_init() >= 0;
  (void)ready;
}

// label || a || b, the bytes each tag covers.
std::vector<std::uint8_t> message(std::string_view label, const KeyNonce& a, const KeyNonce& b) {
  std::vector<std::uint8_t> msg(label.size() + a.size() + b.size());
  std::memcpy(msg.data(), label.data(), label.size());
  std::memcpy(msg.data() + label.size(), a.data(), a.size());
  std::memcpy(msg.data() + label.size() + a.size(), b.data(), b.size());
  return msg;
}

std::array<std::uint8_t, kKeyTagBytes> tag(const SessionKey& key, std::string_view label,
                                           const KeyNonce& a, const KeyNonce& b) {
  static_assert(crypto_auth_KEYBYTES == kSessionKeyBytes && crypto_auth_BYTES == kKeyTagBytes);
  const auto msg = message(label, a, b);
  std::array<std::uint8_t, kKeyTagBytes> out{};
  crypto_auth(out.data(), msg.data(), msg.size(), key.data());
  return out;
}

bool verify(const std::uint8_t* t, const SessionKey& key, std::string_view label, const KeyNonce& a,
            const KeyNonce& b) {
  const auto msg = message(label, a, b);
  return crypto_auth_verify(t, msg.data(), msg.size(), key.data()) == 0;
}

constexpr std::string_view kReplicaLabel = "IMC replica";
constexpr std::string_view kMasterLabel = "IMC master";

}  // namespace

base::Result<SessionKey> parse_session_key(std::string_view text, const std::string& name) {
  std::size_t end = text.size();
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r' || text[end - 1] == ' ' ||
                     text[end - 1] == '\t'))
    --end;
  text = text.substr(0, end);
  if (text.size() != 2 * kSessionKeyBytes)
    return base::Error{base::ErrorKind::bad_value,
                       name,
                       {},
                       "session key",
                       "64 hex digits",
                       std::to_string(text.size()) + " characters"};
  SessionKey key{};
  std::size_t bin_len = 0;
  if (sodium_hex2bin(key.data(), key.size(), text.data(), text.size(), nullptr, &bin_len,
                     nullptr) != 0 ||
      bin_len != kSessionKeyBytes)
    return base::Error{base::ErrorKind::bad_value, name, {}, "session key", "64 hex digits",
                       "other characters"};
  return key;
}

base::Result<SessionKey> load_session_key(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return base::Error{base::ErrorKind::io, path, {}, "cannot read the key file"};
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() > 1024)
    return base::Error{base::ErrorKind::bad_value,
                       path,
                       {},
                       "session key",
                       "64 hex digits",
                       std::to_string(text.size()) + " characters"};
  return parse_session_key(text, path);
}

std::string new_session_key_hex() {
  ensure_sodium();
  SessionKey key{};
  crypto_auth_keygen(key.data());
  std::string hex(2 * kSessionKeyBytes + 1, '\0');
  sodium_bin2hex(hex.data(), hex.size(), key.data(), key.size());
  hex.pop_back();
  sodium_memzero(key.data(), key.size());
  return hex;
}

KeyNonce random_key_nonce() {
  ensure_sodium();
  KeyNonce n{};
  randombytes_buf(n.data(), n.size());
  return n;
}

std::vector<std::uint8_t> KeyServer::challenge() const {
  std::vector<std::uint8_t> out(kKeyChallengeBytes);
  std::memcpy(out.data(), kKeyMagic.data(), kKeyMagic.size());
  std::memcpy(out.data() + kKeyMagic.size(), nonce_.data(), nonce_.size());
  return out;
}

KeyServer::State KeyServer::feed(std::span<const std::uint8_t> bytes) {
  if (state_ != State::waiting) {
    if (state_ == State::verified) rest_.insert(rest_.end(), bytes.begin(), bytes.end());
    return state_;
  }
  const std::size_t take = std::min(bytes.size(), kKeyAnswerBytes - got_.size());
  got_.insert(got_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(take));
  if (got_.size() < kKeyAnswerBytes) return state_;
  KeyNonce theirs{};
  std::copy_n(got_.begin(), kKeyNonceBytes, theirs.begin());
  if (!verify(got_.data() + kKeyNonceBytes, key_, kReplicaLabel, nonce_, theirs)) {
    state_ = State::refused;
    return state_;
  }
  const auto p = tag(key_, kMasterLabel, theirs, nonce_);
  proof_.assign(p.begin(), p.end());
  rest_.assign(bytes.begin() + static_cast<std::ptrdiff_t>(take), bytes.end());
  state_ = State::verified;
  return state_;
}

KeyClient::State KeyClient::feed(std::span<const std::uint8_t> bytes) {
  got_.insert(got_.end(), bytes.begin(), bytes.end());
  if (state_ == State::waiting_challenge) {
    if (got_.size() < kKeyChallengeBytes) {
      if (!std::equal(got_.begin(), got_.end(), kKeyMagic.begin())) {
        why_ = "the master sent no key challenge (is [network] key_file set on the master?)";
        state_ = State::refused;
      }
      return state_;
    }
    if (!std::equal(kKeyMagic.begin(), kKeyMagic.end(), got_.begin())) {
      why_ = "the master sent no key challenge (is [network] key_file set on the master?)";
      state_ = State::refused;
      return state_;
    }
    std::copy_n(got_.begin() + 8, kKeyNonceBytes, server_nonce_.begin());
    const auto t = tag(key_, kReplicaLabel, server_nonce_, nonce_);
    answer_.assign(nonce_.begin(), nonce_.end());
    answer_.insert(answer_.end(), t.begin(), t.end());
    got_.erase(got_.begin(), got_.begin() + kKeyChallengeBytes);
    state_ = State::answered;
  }
  if (state_ == State::answered && got_.size() >= kKeyTagBytes) {
    if (!verify(got_.data(), key_, kMasterLabel, nonce_, server_nonce_)) {
      why_ = "the master's key proof does not verify (another session key?)";
      state_ = State::refused;
      return state_;
    }
    rest_.assign(got_.begin() + kKeyTagBytes, got_.end());
    got_.clear();
    state_ = State::verified;
  }
  return state_;
}

bool looks_like_key_challenge(std::span<const std::uint8_t> bytes) {
  const std::size_t n = std::min(bytes.size(), kKeyMagic.size());
  return n > 0 && std::equal(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n),
                             kKeyMagic.begin());
}

}  // namespace imc::protocol::net
#else  // a build without libsodium: a key file is refused with this message

namespace imc::protocol::net {
namespace {
base::Error no_sodium(const std::string& name) {
  return base::Error{base::ErrorKind::unsupported,
                     name,
                     {},
                     "this build has no libsodium (libsodium-dev): no session key"};
}
}  // namespace
base::Result<SessionKey> parse_session_key(std::string_view, const std::string& name) {
  return no_sodium(name);
}
base::Result<SessionKey> load_session_key(const std::string& path) {
  return no_sodium(path);
}
std::string new_session_key_hex() {
  return "";
}
KeyNonce random_key_nonce() {
  return {};
}
std::vector<std::uint8_t> KeyServer::challenge() const {
  return {};
}
KeyServer::State KeyServer::feed(std::span<const std::uint8_t>) {
  return State::refused;
}
KeyClient::State KeyClient::feed(std::span<const std::uint8_t>) {
  why_ = "this build has no libsodium";
  return State::refused;
}
bool looks_like_key_challenge(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= kKeyMagic.size() &&
         std::equal(kKeyMagic.begin(), kKeyMagic.end(), bytes.begin());
}
}  // namespace imc::protocol::net
#endif
