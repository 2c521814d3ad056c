// The one error type of IMC: what was wrong (kind), in what (context), where (a byte
// offset, a file line, or nowhere in particular), and the parts of the message (the
// field, what was expected, what came; or a sentence where those do not fit). Every
// decoder, parser, loader and checked operation returns Result<T> or Status, holding
// either a value or an Error; none throws or asserts on input from outside.
// Plain values, no threads. Not on the replicated path (but replicas read it).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace imc::base {

enum class ErrorKind : std::uint8_t {
  // Byte formats: each has one sentence built from field, expected and got.
  truncated_header,  // fewer bytes than the fixed header needs
  truncated_body,    // fewer bytes than the body's fields need
  over_limit,        // a length or count above a configured limit
  unknown_category,  // command header names no known category
  unknown_command,   // command subheader names no command of its category
  bad_value,         // a field outside its allowed set (enum, bool, magic, flags, range)
  bad_version,       // protocol or format version this build does not speak
  server_only,       // a server-only command arrived from a client
  corrupt_zlib,      // zlib refused the compressed data
  size_mismatch,     // decompressed (or declared) size differs from the header
  bad_hash,          // content hash differs from the header
  bad_checksum,      // frame, chunk or datagram checksum differs
  trailing_bytes,    // bytes left after a complete message
  // Text formats, files and operations: usually a sentence (detail).
  syntax,            // text that does not follow its grammar (OBJ, PLY, TOML, tracking)
  invalid_argument,  // a caller's parameter outside its domain (an operation, a flag)
  bad_structure,     // parts that do not fit together (mesh topology, a hash chain)
  unsupported,       // a format, extension or feature this build does not handle
  io,                // a file or socket that could not be opened, read or written
};

// The kind's name as in this enum ("truncated_header"), for logs and JSON.
[[nodiscard]] const char* kind_name(ErrorKind kind);

// Where in the input the error is. Only a location that exists is recorded and printed:
// a byte offset in a stream, file or buffer, or a 1-based line (and column) of a text.
class Location {
 public:
  constexpr Location() = default;  // nowhere in particular
  static constexpr Location at_offset(std::uint64_t offset) { return {Kind::offset, offset, 0}; }
  static constexpr Location at_line(std::uint64_t line, std::uint64_t column = 0) {
    return {Kind::line, line, column};
  }

  [[nodiscard]] constexpr bool is_none() const { return kind_ == Kind::none; }
  [[nodiscard]] constexpr std::optional<std::uint64_t> offset() const {
    return kind_ == Kind::offset ? std::optional<std::uint64_t>(value_) : std::nullopt;
  }
  [[nodiscard]] constexpr std::optional<std::uint64_t> line() const {
    return kind_ == Kind::line ? std::optional<std::uint64_t>(value_) : std::nullopt;
  }
  [[nodiscard]] constexpr std::uint64_t column() const { return column_; }  // 0: none

  // " at offset N", ":LINE" or ":LINE:COLUMN", or "" (appended to the context).
  [[nodiscard]] std::string suffix() const;
  constexpr bool operator==(const Location&) const = default;

 private:
  enum class Kind : std::uint8_t { none, offset, line };
  constexpr Location(Kind k, std::uint64_t v, std::uint64_t c) : kind_(k), value_(v), column_(c) {}
  Kind kind_ = Kind::none;
  std::uint64_t value_ = 0;
  std::uint64_t column_ = 0;
};

inline constexpr Location at_offset(std::uint64_t offset) {
  return Location::at_offset(offset);
}
inline constexpr Location at_line(std::uint64_t line, std::uint64_t column = 0) {
  return Location::at_line(line, column);
}

class Error {
 public:
  // The structured form: the kind's sentence built from field, expected and got, e.g.
  // {over_limit, "frame", at_offset(1832), "length", "65536", "70000"} reads
  // "frame at offset 1832: length 70000 exceeds max 65536".
  Error(ErrorKind kind, std::string context, Location where, std::string field,
        std::string expected, std::string got);
  // The described form: a sentence says what was wrong, e.g. {syntax, "cube.obj",
  // at_line(12), "face index 9 out of range (8 vertices)"} reads
  // "cube.obj:12: face index 9 out of range (8 vertices)".
  Error(ErrorKind kind, std::string context, Location where, std::string detail);

  [[nodiscard]] ErrorKind kind() const { return kind_; }
  // What was being read or done: "frame", "ACTION", "bunny.ply", "add_face"; may be empty.
  [[nodiscard]] const std::string& context() const { return context_; }
  [[nodiscard]] const Location& where() const { return where_; }
  [[nodiscard]] const std::string& field() const { return field_; }        // "length"
  [[nodiscard]] const std::string& expected() const { return expected_; }  // "65536"
  [[nodiscard]] const std::string& got() const { return got_; }            // "70000"
  [[nodiscard]] const std::string& detail() const { return detail_; }      // the sentence

  // The one human-readable form, asserted verbatim by the tests:
  // "<context><location>: <sentence>", the location only where there is one:
  // "frame at offset 1832: length 70000 exceeds max 65536", "bunny.ply:17: expected 3
  // vertex indices, got 2", "HELLO: unsupported protocol version: expected 1, got 7".
  [[nodiscard]] std::string message() const;

  // The same error seen from an enclosing step: "pipe" + "add_face: ..." reads
  // "pipe: add_face: ...". The location stays the inner one.
  Error& within(std::string_view outer);
  // The same error with its context replaced (a decoder's "command" becomes the
  // reader's "capture chunk 2 payload"); location and parts stay.
  Error& set_context(std::string context);
  // The same error with its byte offset moved by `delta` (a nested buffer's offsets
  // counted from the enclosing one); no effect without an offset.
  Error& shift_offset(std::uint64_t delta);

  bool operator==(const Error&) const = default;

 private:
  ErrorKind kind_;
  std::string context_;
  Location where_;
  std::string field_;
  std::string expected_;
  std::string got_;
  std::string detail_;
};

// Prints message(); lets test frameworks and logs show an Error as it reads.
std::ostream& operator<<(std::ostream& out, const Error& error);

// Either a T or an Error. Minimal on purpose: C++20 has no std::expected.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  // value() and error() on the wrong alternative are programmer bugs (they throw
  // std::bad_variant_access).
  [[nodiscard]] T& value() & { return std::get<0>(v_); }
  [[nodiscard]] const T& value() const& { return std::get<0>(v_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(v_)); }
  [[nodiscard]] T& operator*() & { return value(); }
  [[nodiscard]] const T& operator*() const& { return value(); }
  [[nodiscard]] T&& operator*() && { return std::get<0>(std::move(v_)); }
  [[nodiscard]] T* operator->() { return &value(); }
  [[nodiscard]] const T* operator->() const { return &value(); }
  [[nodiscard]] const Error& error() const& { return std::get<1>(v_); }
  [[nodiscard]] Error&& error() && { return std::get<1>(std::move(v_)); }

 private:
  std::variant<T, Error> v_;
};

// Result of an operation that yields nothing but may fail.
struct Ok {
  bool operator==(const Ok&) const = default;
};
using Status = Result<Ok>;

}  // namespace imc::base
