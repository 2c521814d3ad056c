// base/json.h: the escaping every program's --json output goes through.
#include "base/json.h"

#include <doctest/doctest.h>

#include <string>

using imc::base::json_escape;
using imc::base::json_string;

TEST_CASE("json: quote and backslash are escaped, control characters as \\u00XX") {
  CHECK(json_escape("plain text") == "plain text");
  CHECK(json_escape("say \"hi\"") == "say \\\"hi\\\"");
  CHECK(json_escape("C:\\x") == "C:\\\\x");
  CHECK(json_escape(std::string("a\nb\tc\x01", 6)) == "a\\u000ab\\u0009c\\u0001");
  CHECK(json_escape("caf\xc3\xa9") == "caf\xc3\xa9");  // UTF-8 bytes pass as they are
}

TEST_CASE("json: json_string quotes the escaped text") {
  CHECK(json_string("") == "\"\"");
  CHECK(json_string("a\"b") == "\"a\\\"b\"");
}
