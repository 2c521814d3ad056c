#include "protocol/error.h"

namespace imc::protocol {

std::string Error::message() const {
  std::string where = context + " at offset " + std::to_string(offset) + ": ";
  switch (kind) {
    case ErrorKind::truncated_header:
      return where + "truncated header: need " + expected + " bytes for " + field + ", " + got +
             " left";
    case ErrorKind::truncated_body:
      return where + "truncated body: need " + expected + " bytes for " + field + ", " + got +
             " left";
    case ErrorKind::over_limit:
      return where + field + " " + got + " exceeds max " + expected;
    case ErrorKind::unknown_category:
      return where + "unknown category " + got;
    case ErrorKind::unknown_command:
      return where + "unknown command " + got + " in category " + expected;
    case ErrorKind::bad_value:
      return where + field + ": expected " + expected + ", got " + got;
    case ErrorKind::bad_version:
      return where + "unsupported " + field + ": expected " + expected + ", got " + got;
    case ErrorKind::server_only:
      return where + "server-only command " + got + " from a client";
    case ErrorKind::corrupt_zlib:
      return where + "corrupt zlib data in " + field + ": " + got;
    case ErrorKind::size_mismatch:
      return where + field + " mismatch: header says " + expected + ", data gives " + got;
    case ErrorKind::bad_hash:
      return where + "bad " + field + ": header says " + expected + ", content hashes to " + got;
    case ErrorKind::bad_checksum:
      return where + "bad " + field + ": stored " + expected + ", computed " + got;
    case ErrorKind::trailing_bytes:
      return where + got + " trailing bytes after " + field;
  }
  return where + "unknown error";
}

}  // namespace imc::protocol
