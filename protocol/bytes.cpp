#include "protocol/bytes.h"

namespace imc::protocol {

using base::ErrorKind;

void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint16_t load_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t load_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint64_t load_u64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(load_u32(p)) |
         (static_cast<std::uint64_t>(load_u32(p + 4)) << 32);
}
std::string hex64(std::uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s = "0x";
  for (int i = 15; i >= 0; --i) s.push_back(kDigits[(v >> (4 * i)) & 0xF]);
  return s;
}

void Writer::string(const char*, const std::string& s) {
  put_u32(out_, static_cast<std::uint32_t>(s.size()));
  out_.insert(out_.end(), s.begin(), s.end());
}
void Writer::blob(const char*, const std::vector<std::uint8_t>& b) {
  put_u32(out_, static_cast<std::uint32_t>(b.size()));
  out_.insert(out_.end(), b.begin(), b.end());
}

bool Reader::fail_at(std::uint64_t at, base::ErrorKind kind, std::string field,
                     std::string expected, std::string got) {
  if (ok_) {
    ok_ = false;
    error_.emplace(kind, context_, base::at_offset(at), std::move(field), std::move(expected),
                   std::move(got));
  }
  return false;
}

bool Reader::fail(base::Error error) {
  if (ok_) {
    ok_ = false;
    error_.emplace(std::move(error));
  }
  return false;
}

bool Reader::need(std::size_t n, const char* field) {
  if (!ok_) return false;
  if (remaining() >= n) return true;
  return fail_at(offset(), in_body_ ? ErrorKind::truncated_body : ErrorKind::truncated_header,
                 field, std::to_string(n), std::to_string(remaining()));
}

bool Reader::u8(const char* field, std::uint8_t& v) {
  if (!need(1, field)) return false;
  v = bytes_[pos_++];
  return true;
}
bool Reader::u16(const char* field, std::uint16_t& v) {
  if (!need(2, field)) return false;
  v = load_u16(bytes_.data() + pos_);
  pos_ += 2;
  return true;
}
bool Reader::u32(const char* field, std::uint32_t& v) {
  if (!need(4, field)) return false;
  v = load_u32(bytes_.data() + pos_);
  pos_ += 4;
  return true;
}
bool Reader::u64(const char* field, std::uint64_t& v) {
  if (!need(8, field)) return false;
  v = load_u64(bytes_.data() + pos_);
  pos_ += 8;
  return true;
}
bool Reader::f32(const char* field, float& v) {
  std::uint32_t bits = 0;
  if (!u32(field, bits)) return false;
  v = std::bit_cast<float>(bits);
  return true;
}
bool Reader::boolean(const char* field, bool& v) {
  const std::uint64_t at = offset();
  std::uint8_t raw = 0;
  if (!u8(field, raw)) return false;
  if (raw > 1) return fail_at(at, ErrorKind::bad_value, field, "0 or 1", std::to_string(raw));
  v = raw == 1;
  return true;
}

// Length prefix checked against the limit and the bytes left, before any allocation.
bool Reader::length(const char* field, std::uint32_t max, std::uint32_t& n) {
  const std::uint64_t at = offset();
  if (!u32(field, n)) return false;
  if (n > max) {
    return fail_at(at, ErrorKind::over_limit, std::string(field) + " length", std::to_string(max),
                   std::to_string(n));
  }
  return need(n, field);
}
bool Reader::string(const char* field, std::string& s) {
  std::uint32_t n = 0;
  if (!length(field, limits_.max_string_bytes, n)) return false;
  s.assign(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
  pos_ += n;
  return true;
}
bool Reader::blob(const char* field, std::vector<std::uint8_t>& b) {
  std::uint32_t n = 0;
  if (!length(field, limits_.max_blob_bytes, n)) return false;
  b.assign(bytes_.begin() + static_cast<std::ptrdiff_t>(pos_),
           bytes_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
  pos_ += n;
  return true;
}
bool Reader::count(const char* field, std::uint32_t& n, std::uint32_t min_item_bytes) {
  const std::uint64_t at = offset();
  if (!u32(field, n)) return false;
  if (n > limits_.max_list_items) {
    return fail_at(at, ErrorKind::over_limit, std::string(field) + " count",
                   std::to_string(limits_.max_list_items), std::to_string(n));
  }
  return need(static_cast<std::size_t>(n) * min_item_bytes, field);
}

bool Reader::expect_end(const char* what) {
  if (!ok_) return false;
  if (remaining() == 0) return true;
  return fail_at(offset(), ErrorKind::trailing_bytes, what, "0", std::to_string(remaining()));
}

}  // namespace imc::protocol
