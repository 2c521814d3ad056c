// Error values of every IMC codec: what was wrong (kind), where (context + offset),
// which field, what was expected and what came. Decoders never throw or assert on
// bytes from outside; they return Result<T> holding either a value or an Error.
// Plain values, no threads. Not on the replicated path (but replicas read it).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace imc::protocol {

enum class ErrorKind : std::uint8_t {
  truncated_header,  // fewer bytes than the fixed header needs
  truncated_body,    // fewer bytes than the body's fields need
  over_limit,        // a length or count above a configured Limits value
  unknown_category,  // command header names no known category
  unknown_command,   // command subheader names no command of its category
  bad_value,         // a field outside its allowed set (enum, bool, magic, flags)
  bad_version,       // protocol or format version this build does not speak
  server_only,       // a server-only command arrived from a client
  corrupt_zlib,      // zlib refused the compressed data
  size_mismatch,     // decompressed (or declared) size differs from the header
  bad_hash,          // snapshot content hash differs from the header
  bad_checksum,      // frame or datagram checksum differs
  trailing_bytes,    // bytes left after a complete message
};

struct Error {
  ErrorKind kind = ErrorKind::bad_value;
  std::string context;       // "frame", "command", "ACTION", "snapshot", "sync buffer"
  std::uint64_t offset = 0;  // byte offset in the stream / buffer where it went wrong
  std::string field;         // "length", "vertex_degree", ...
  std::string expected;      // bound, byte count or value that was expected
  std::string got;           // what came

  // The one human-readable form, asserted verbatim by the tests, e.g.
  // "frame at offset 1832: length 70000 exceeds max 65536".
  [[nodiscard]] std::string message() const;
  bool operator==(const Error&) const = default;
};

// Either a T or an Error. Minimal on purpose: C++20 has no std::expected.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  [[nodiscard]] T& value() & { return std::get<0>(v_); }
  [[nodiscard]] const T& value() const& { return std::get<0>(v_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(v_)); }
  [[nodiscard]] const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result of an operation that yields nothing but may fail.
struct Ok {
  bool operator==(const Ok&) const = default;
};
using Status = Result<Ok>;

}  // namespace imc::protocol
