// base::Error, Result and Status: the message forms (context, location only where one
// exists, the kind's sentence or the detail), wrapping, and the Result accessors.
#include "base/error.h"

#include <doctest/doctest.h>

#include <sstream>
#include <string>

using imc::base::at_line;
using imc::base::at_offset;
using imc::base::Error;
using imc::base::ErrorKind;
using imc::base::Location;
using imc::base::Ok;
using imc::base::Result;
using imc::base::Status;

TEST_CASE("error: every structured kind has its sentence, after context and offset") {
  auto msg = [](ErrorKind k, const char* field, const char* expected, const char* got) {
    return Error{k, "frame", at_offset(9), field, expected, got}.message();
  };
  CHECK(msg(ErrorKind::truncated_header, "category", "1", "0") ==
        "frame at offset 9: truncated header: need 1 bytes for category, 0 left");
  CHECK(msg(ErrorKind::truncated_body, "vertex_degree", "4", "2") ==
        "frame at offset 9: truncated body: need 4 bytes for vertex_degree, 2 left");
  CHECK(msg(ErrorKind::over_limit, "length", "65536", "70000") ==
        "frame at offset 9: length 70000 exceeds max 65536");
  CHECK(msg(ErrorKind::unknown_category, "category", "", "9") ==
        "frame at offset 9: unknown category 9");
  CHECK(msg(ErrorKind::unknown_command, "command", "MODELLER", "77") ==
        "frame at offset 9: unknown command 77 in category MODELLER");
  CHECK(msg(ErrorKind::bad_value, "mode", "0..2", "7") ==
        "frame at offset 9: mode: expected 0..2, got 7");
  CHECK(msg(ErrorKind::bad_version, "version", "2", "1") ==
        "frame at offset 9: unsupported version: expected 2, got 1");
  CHECK(msg(ErrorKind::server_only, "command", "", "SERVER_SHUTDOWN") ==
        "frame at offset 9: server-only command SERVER_SHUTDOWN from a client");
  CHECK(msg(ErrorKind::corrupt_zlib, "payload", "", "incorrect header check") ==
        "frame at offset 9: corrupt zlib data in payload: incorrect header check");
  CHECK(msg(ErrorKind::size_mismatch, "raw size", "900", "850") ==
        "frame at offset 9: raw size mismatch: header says 900, data gives 850");
  CHECK(msg(ErrorKind::bad_hash, "state hash", "0x1", "0x2") ==
        "frame at offset 9: bad state hash: header says 0x1, content hashes to 0x2");
  CHECK(msg(ErrorKind::bad_checksum, "checksum", "0x1", "0x2") ==
        "frame at offset 9: bad checksum: stored 0x1, computed 0x2");
  CHECK(msg(ErrorKind::trailing_bytes, "body", "0", "1") ==
        "frame at offset 9: 1 trailing bytes after body");
}

TEST_CASE("error: no location, no fake offset") {
  const Error e{ErrorKind::bad_version, "HELLO", {}, "protocol version", "1", "7"};
  CHECK(e.message() == "HELLO: unsupported protocol version: expected 1, got 7");
  CHECK(e.where().is_none());
  CHECK_FALSE(e.where().offset());
  CHECK(e.message().find("offset") == std::string::npos);
  // bad_value without a `got` (or without an `expected`) leaves that part out.
  CHECK(Error{ErrorKind::bad_value, "room.toml", {}, "audio.enabled", "a boolean", ""}.message() ==
        "room.toml: audio.enabled: expected a boolean");
  CHECK(Error{ErrorKind::bad_value, "", {}, "", "", ""}.message().empty());
}

TEST_CASE("error: a line, a line and column, or an offset without context") {
  CHECK(Error{ErrorKind::syntax, "cube.obj", at_line(12), "face index 9 out of range (8 vertices)"}
            .message() == "cube.obj:12: face index 9 out of range (8 vertices)");
  CHECK(Error{ErrorKind::syntax, "bad.toml", at_line(1, 6), "expected a table name"}.message() ==
        "bad.toml:1:6: expected a table name");
  CHECK(Error{ErrorKind::syntax, "", at_line(3), "x"}.message() == "line 3: x");
  CHECK(Error{ErrorKind::syntax, "", at_offset(4), "x"}.message() == "at offset 4: x");
  CHECK(Error{ErrorKind::io, "", {}, "cannot open file"}.message() == "cannot open file");
  CHECK(at_line(7).line() == 7u);
  CHECK(at_line(7, 2).column() == 2u);
  CHECK_FALSE(at_line(7).offset());
  CHECK(at_offset(5).offset() == 5u);
  CHECK(Location{} == Location{});
  CHECK_FALSE(at_offset(5) == at_line(5));
}

TEST_CASE("error: the detail replaces the kind's sentence; parts are kept") {
  const Error e{ErrorKind::truncated_body, "broken.ply", at_offset(1043),
                "file ends inside vertex 17 of 24"};
  CHECK(e.message() == "broken.ply at offset 1043: file ends inside vertex 17 of 24");
  CHECK(e.kind() == ErrorKind::truncated_body);
  CHECK(e.context() == "broken.ply");
  CHECK(e.detail() == "file ends inside vertex 17 of 24");
  CHECK(e.field().empty());
  CHECK(std::string(imc::base::kind_name(e.kind())) == "truncated_body");
}

TEST_CASE("error: within, set_context and shift_offset") {
  Error e{ErrorKind::bad_structure, "add_face", {}, "vertex 3 would become non-manifold"};
  e.within("pipe");
  CHECK(e.message() == "pipe: add_face: vertex 3 would become non-manifold");
  Error bare{ErrorKind::invalid_argument, "", {}, "bad address 'x': invalid"};
  CHECK(bare.within("listen").message() == "listen: bad address 'x': invalid");
  Error at{ErrorKind::bad_value, "command", at_offset(2), "kind", "0..5", "9"};
  at.set_context("capture chunk 2 payload").shift_offset(10);
  CHECK(at.message() == "capture chunk 2 payload at offset 12: kind: expected 0..5, got 9");
  Error none{ErrorKind::io, "x", {}, "gone"};
  CHECK(none.shift_offset(10).where().is_none());
  std::ostringstream out;
  out << at;
  CHECK(out.str() == at.message());
}

TEST_CASE("result: a value or an error") {
  Result<int> good = 7;
  REQUIRE(good.ok());
  CHECK(static_cast<bool>(good));
  CHECK(good.value() == 7);
  CHECK(*good == 7);
  Result<std::string> text = std::string("abc");
  CHECK(text->size() == 3);
  CHECK(std::move(text).value() == "abc");
  Result<int> bad = Error{ErrorKind::bad_value, "x", {}, "f", "1", "2"};
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message() == "x: f: expected 1, got 2");
  Error moved = std::move(bad).error();
  CHECK(moved.field() == "f");
  const Status fine = Ok{};
  CHECK(fine.ok());
  const Status failed = Error{ErrorKind::io, "f", {}, "write error"};
  CHECK(failed.error() == Error{ErrorKind::io, "f", {}, "write error"});
}
