// imc-mesh's report (mesh/commands/report.h): the same items as lines or one JSON
// object, lists after the single values.
#include "mesh/commands/report.h"

#include <doctest/doctest.h>

using imc::mesh::commands::Report;

TEST_CASE("mesh report: lines and JSON hold the same keys in the same order") {
  Report r;
  r.add_text("file", "a \"b\".obj");
  r.add("faces", 12);
  r.add_raw("scale", "0.5");
  r.add_list("warning", {"one", "two"});
  r.add_list("violation", {});
  CHECK(r.text(false) == "file: a \"b\".obj\nfaces: 12\nscale: 0.5\nwarning: one\nwarning: two\n");
  CHECK(r.text(true) ==
        "{\"file\":\"a \\\"b\\\".obj\",\"faces\":12,\"scale\":0.5,\"warning\":[\"one\",\"two\"],"
        "\"violation\":[]}\n");
  CHECK(Report{}.text(true) == "{}\n");
  CHECK(Report{}.text(false).empty());
}
