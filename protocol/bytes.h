// Explicit little-endian encoding: a Writer that appends fields to a byte vector and a
// bounds-checked Reader that decodes them, with the same method names so one
// `fields(Stream&, T&)` template per message defines its layout for both directions.
// The Reader records the first failure as an Error (field, offset, expected, got) and
// turns every later read into a no-op. Floats travel as their binary32 bit patterns.
// Plain values, single-threaded. Not on the replicated path.
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "base/error.h"
#include "protocol/limits.h"

namespace imc::protocol {

using Bytes = std::vector<std::uint8_t>;  // same alias as command.h

void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v);
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v);
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v);
[[nodiscard]] std::uint16_t load_u16(const std::uint8_t* p);
[[nodiscard]] std::uint32_t load_u32(const std::uint8_t* p);
[[nodiscard]] std::uint64_t load_u64(const std::uint8_t* p);
// "0x" + 16 lower-case hex digits, the form hashes take in error messages.
[[nodiscard]] std::string hex64(std::uint64_t v);

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}

  void u8(const char*, std::uint8_t v) { out_.push_back(v); }
  void u16(const char*, std::uint16_t v) { put_u16(out_, v); }
  void u32(const char*, std::uint32_t v) { put_u32(out_, v); }
  void u64(const char*, std::uint64_t v) { put_u64(out_, v); }
  void f32(const char*, float v) { put_u32(out_, std::bit_cast<std::uint32_t>(v)); }
  void boolean(const char*, bool v) { out_.push_back(v ? 1 : 0); }
  template <class E>
  void enumeration(const char*, E v, E /*max*/) {
    out_.push_back(static_cast<std::uint8_t>(v));
  }
  void string(const char*, const std::string& s);              // u32 length + bytes
  void blob(const char*, const std::vector<std::uint8_t>& b);  // u32 length + bytes
  void count(const char*, std::uint32_t n, std::uint32_t /*min_item_bytes*/) { put_u32(out_, n); }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  Reader(std::span<const std::uint8_t> bytes, std::string context, std::uint64_t base_offset,
         Limits limits)
      : bytes_(bytes), context_(std::move(context)), base_(base_offset), limits_(limits) {}

  // Messages name the command once its header is known; truncation is then "body".
  void enter_body(std::string context) {
    context_ = std::move(context);
    in_body_ = true;
  }

  bool u8(const char* field, std::uint8_t& v);
  bool u16(const char* field, std::uint16_t& v);
  bool u32(const char* field, std::uint32_t& v);
  bool u64(const char* field, std::uint64_t& v);
  bool f32(const char* field, float& v);
  bool boolean(const char* field, bool& v);  // 0 or 1, anything else is bad_value
  template <class E>
  bool enumeration(const char* field, E& v, E max) {
    const std::uint64_t at = offset();
    std::uint8_t raw = 0;
    if (!u8(field, raw)) return false;
    if (raw > static_cast<std::uint8_t>(max)) {
      return fail_at(at, base::ErrorKind::bad_value, field,
                     "0.." + std::to_string(static_cast<unsigned>(max)), std::to_string(raw));
    }
    v = static_cast<E>(raw);
    return true;
  }
  bool string(const char* field, std::string& s);              // <= max_string_bytes
  bool blob(const char* field, std::vector<std::uint8_t>& b);  // <= max_blob_bytes
  // A list length: <= max_list_items and no more items than the bytes left can hold.
  bool count(const char* field, std::uint32_t& n, std::uint32_t min_item_bytes);
  // Steps over `n` bytes a nested decoder read.
  bool skip(const char* field, std::size_t n) {
    if (!need(n, field)) return false;
    pos_ += n;
    return true;
  }

  // Records the first failure (at byte offset `at` of the stream); later ones are ignored.
  bool fail_at(std::uint64_t at, base::ErrorKind kind, std::string field, std::string expected,
               std::string got);
  // Records `error` whole as the first failure (a nested decoder's, already at this
  // stream's offsets); later ones are ignored.
  bool fail(base::Error error);
  // Succeeds only when every byte was consumed.
  bool expect_end(const char* what);

  [[nodiscard]] bool ok() const { return ok_; }
  // The first failure; only when !ok().
  [[nodiscard]] const base::Error& error() const { return *error_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - pos_; }
  [[nodiscard]] std::uint64_t offset() const { return base_ + pos_; }
  [[nodiscard]] const Limits& limits() const { return limits_; }
  // What the messages name ("command", "ACTION", "capture chunk 2 payload").
  [[nodiscard]] const std::string& context() const { return context_; }

 private:
  bool need(std::size_t n, const char* field);
  bool length(const char* field, std::uint32_t max, std::uint32_t& n);

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  std::string context_;
  std::uint64_t base_;
  Limits limits_;
  bool in_body_ = false;
  bool ok_ = true;
  std::optional<base::Error> error_;
};

}  // namespace imc::protocol
