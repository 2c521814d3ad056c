#include "base/error.h"

#include <ostream>

namespace imc::base {

const char* kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::truncated_header:
      return "truncated_header";
    case ErrorKind::truncated_body:
      return "truncated_body";
    case ErrorKind::over_limit:
      return "over_limit";
    case ErrorKind::unknown_category:
      return "unknown_category";
    case ErrorKind::unknown_command:
      return "unknown_command";
    case ErrorKind::bad_value:
      return "bad_value";
    case ErrorKind::bad_version:
      return "bad_version";
    case ErrorKind::server_only:
      return "server_only";
    case ErrorKind::corrupt_zlib:
      return "corrupt_zlib";
    case ErrorKind::size_mismatch:
      return "size_mismatch";
    case ErrorKind::bad_hash:
      return "bad_hash";
    case ErrorKind::bad_checksum:
      return "bad_checksum";
    case ErrorKind::trailing_bytes:
      return "trailing_bytes";
    case ErrorKind::syntax:
      return "syntax";
    case ErrorKind::invalid_argument:
      return "invalid_argument";
    case ErrorKind::bad_structure:
      return "bad_structure";
    case ErrorKind::unsupported:
      return "unsupported";
    case ErrorKind::io:
      return "io";
  }
  return "unknown";
}

// Strings are built by append: gcc 12 warns (-Wrestrict, a false positive) on some
// "literal" + std::string expressions at -O3.
std::string Location::suffix() const {
  std::string s;
  switch (kind_) {
    case Kind::offset:
      s.append(" at offset ").append(std::to_string(value_));
      break;
    case Kind::line:
      s.append(":").append(std::to_string(value_));
      if (column_ != 0) s.append(":").append(std::to_string(column_));
      break;
    case Kind::none:
      break;
  }
  return s;
}

Error::Error(ErrorKind kind, std::string context, Location where, std::string field,
             std::string expected, std::string got)
    : kind_(kind),
      context_(std::move(context)),
      where_(where),
      field_(std::move(field)),
      expected_(std::move(expected)),
      got_(std::move(got)) {}

Error::Error(ErrorKind kind, std::string context, Location where, std::string detail)
    : kind_(kind), context_(std::move(context)), where_(where), detail_(std::move(detail)) {}

namespace {

// The kind's sentence from field, expected and got.
std::string structured(ErrorKind kind, const std::string& field, const std::string& expected,
                       const std::string& got) {
  switch (kind) {
    case ErrorKind::truncated_header:
      return "truncated header: need " + expected + " bytes for " + field + ", " + got + " left";
    case ErrorKind::truncated_body:
      return "truncated body: need " + expected + " bytes for " + field + ", " + got + " left";
    case ErrorKind::over_limit:
      return field + " " + got + " exceeds max " + expected;
    case ErrorKind::unknown_category:
      return "unknown category " + got;
    case ErrorKind::unknown_command:
      return "unknown command " + got + " in category " + expected;
    case ErrorKind::bad_version:
      return "unsupported " + field + ": expected " + expected + ", got " + got;
    case ErrorKind::server_only:
      return "server-only command " + got + " from a client";
    case ErrorKind::corrupt_zlib:
      return "corrupt zlib data in " + field + ": " + got;
    case ErrorKind::size_mismatch:
      return field + " mismatch: header says " + expected + ", data gives " + got;
    case ErrorKind::bad_hash:
      return "bad " + field + ": header says " + expected + ", content hashes to " + got;
    case ErrorKind::bad_checksum:
      return "bad " + field + ": stored " + expected + ", computed " + got;
    case ErrorKind::trailing_bytes:
      return got + " trailing bytes after " + field;
    case ErrorKind::bad_value:
    case ErrorKind::syntax:
    case ErrorKind::invalid_argument:
    case ErrorKind::bad_structure:
    case ErrorKind::unsupported:
    case ErrorKind::io:
      break;
  }
  // "<field>: expected <expected>, got <got>", each part only when present.
  std::string s = field;
  if (!expected.empty()) s += (s.empty() ? "expected " : ": expected ") + expected;
  if (!got.empty()) s += (expected.empty() ? (s.empty() ? "got " : ": got ") : ", got ") + got;
  return s;
}

}  // namespace

std::string Error::message() const {
  std::string text = context_;
  if (!where_.is_none()) {
    if (!text.empty()) {
      text.append(where_.suffix());
    } else if (where_.offset()) {
      text.append("at offset ").append(std::to_string(*where_.offset()));
    } else {
      text.append("line ").append(where_.suffix().substr(1));
    }
  }
  if (!text.empty()) text.append(": ");
  if (!detail_.empty()) return text.append(detail_);
  return text.append(structured(kind_, field_, expected_, got_));
}

Error& Error::within(std::string_view outer) {
  if (outer.empty()) return *this;
  std::string c(outer);
  if (!context_.empty()) c.append(": ").append(context_);
  context_ = std::move(c);
  return *this;
}

Error& Error::set_context(std::string context) {
  context_ = std::move(context);
  return *this;
}

Error& Error::shift_offset(std::uint64_t delta) {
  if (const auto o = where_.offset()) where_ = Location::at_offset(*o + delta);
  return *this;
}

std::ostream& operator<<(std::ostream& out, const Error& error) {
  return out << error.message();
}

}  // namespace imc::base
