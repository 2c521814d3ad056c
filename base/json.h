// JSON string escaping for the programs' --json output, the text format scripts read
// (imc-mesh, imc-master, imc-replay and its --processes run). Header-only and
// dependency-free (the standard library only), so every layer and imc-replay's
// core-only and mingw-w64 builds (which have no imc_app) use it too. Pure.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace imc::base {

// `s` escaped for the inside of a JSON string: quote and backslash escaped, control
// characters as \u00XX.
inline std::string json_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

// `s` as a quoted JSON string. (Appended, not `"\"" + ... + "\""`: GCC 12 reports a
// false -Wrestrict on that chain at -O3.)
inline std::string json_string(std::string_view s) {
  std::string out(1, '"');
  out += json_escape(s);
  out += '"';
  return out;
}

}  // namespace imc::base
