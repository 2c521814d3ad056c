// The ASCII tracking protocol: parser, writer, request lines, streaming line splitter.
#include "protocol/tracking.h"

#include <doctest/doctest.h>

#include "base/rng.h"

#include <string>

using namespace imc::protocol;

namespace {

// Prefixes `body` with its correct length field.
std::string with_length(const std::string& body) {
  return std::to_string(body.size()) + " " + body;
}

std::string error_of(const std::string& line) {
  auto r = parse_reply(line);
  REQUIRE_FALSE(r.ok());
  return r.error().message();
}

}  // namespace

TEST_CASE("tracking reply: a full reply parses into the frame fields") {
  const std::string line = with_length(
      "#17 Target glasses [0.1,1.7,-0.25][1,0,0,0] Target joystick "
      "[0.3,1.2,-0.5][0.5,0.5,-0.5,0.5] "
      "MarkerPos joy0 [0.75,1,0] MarkerPos joy1 [0,2,0] MarkerPos elbow [1,2,3] "
      "Target other [4,5,6][0,1,0,0]\n");
  auto r = parse_reply(line);
  REQUIRE(r.ok());
  const TrackingFrame& f = r.value();
  CHECK(f.id == 17u);
  REQUIRE(f.glasses);
  CHECK(f.glasses->position == std::array<double, 3>{0.1, 1.7, -0.25});
  CHECK(f.glasses->rotation == std::array<double, 4>{1, 0, 0, 0});
  REQUIRE(f.joystick);
  CHECK(f.joystick->rotation == std::array<double, 4>{0.5, 0.5, -0.5, 0.5});
  REQUIRE(f.buttons);
  CHECK(f.buttons->trigger == 0.75);
  CHECK(f.buttons->pull_out);
  CHECK_FALSE(f.buttons->cursor_up);
  CHECK_FALSE(f.buttons->push_in);
  CHECK(f.buttons->cursor_down);
  REQUIRE(f.other_markers.size() == 1);
  CHECK(f.other_markers[0] == TrackedMarker{"elbow", {1, 2, 3}});
  REQUIRE(f.other_targets.size() == 1);
  CHECK(f.other_targets[0].name == "other");
}

TEST_CASE("tracking reply: empty replies, no id, blanks and CRLF are accepted") {
  auto empty = parse_reply("1 \n");
  REQUIRE(empty.ok());
  CHECK(empty.value() == TrackingFrame{});
  auto id_only = parse_reply("3 #9\n");
  REQUIRE(id_only.ok());
  CHECK(id_only->id == 9u);
  auto spaced = parse_reply(with_length("Target  glasses [ 1 , 2 , 3 ] [1, 0,0 ,0 ] \r\n"));
  REQUIRE(spaced.ok());
  CHECK(spaced->glasses->position == std::array<double, 3>{1, 2, 3});
  // Only joy0: joy1's buttons read as released.
  auto joy0 = parse_reply(with_length("MarkerPos joy0 [0,0,1]\n"));
  REQUIRE(joy0.ok());
  CHECK(*joy0->buttons == JoystickButtons{0.0, false, true, false, false});
}

TEST_CASE("tracking reply: the writer's line parses back to the same frame") {
  TrackingFrame f;
  f.id = 4294967295u;
  f.glasses = TrackedPose{{-0.000001, 1.75, 1e-7}, {0.7071067811865476, 0, 0.7071067811865476, 0}};
  f.joystick = TrackedPose{{0.25, 1.125, -0.5}, {1, 0, 0, 0}};
  f.buttons = JoystickButtons{0.3, false, true, true, false};
  f.other_targets.push_back({"head2", {{1, 2, 3}, {0, 0, 0, 1}}});
  f.other_markers.push_back({"m_1", {-1.5, 0, 12345.678}});
  auto line = write_reply(f);
  REQUIRE(line.ok());
  auto back = parse_reply(line.value());
  REQUIRE(back.ok());
  CHECK(back.value() == f);
  CHECK(write_reply(TrackingFrame{}).value() == "1 \n");
  TrackingFrame simple;
  simple.glasses = TrackedPose{{0, 1.7, 0.5}, {1, 0, 0, 0}};
  CHECK(write_reply(simple).value() == "36 Target glasses [0,1.7,0.5][1,0,0,0]\n");
}

TEST_CASE("tracking reply: the writer refuses bad names and non-finite numbers") {
  TrackingFrame f;
  f.other_markers.push_back({"bad name", {0, 0, 0}});
  auto r = write_reply(f);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "tracking writer: bad marker name 'bad name'");
  TrackingFrame g;
  g.glasses = TrackedPose{{0, 1.0 / 0.0 * 0.0, 0}, {1, 0, 0, 0}};
  auto s = write_reply(g);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message() == "tracking writer: non-finite number in Target 'glasses'");
}

TEST_CASE("tracking reply: wrong length field") {
  CHECK(error_of("57 Target glasses [0,1.7,0.5][1,0,0,0] MarkerPos joy0 [1,0,0]\n") ==
        "tracking reply: length field says 57 bytes, line has 59");
  CHECK(error_of("2 \n") == "tracking reply: length field says 2 bytes, line has 1");
  CHECK(error_of("99999999999 \n") ==
        "tracking reply at offset 0: length field '99999999999' is too large");
}

TEST_CASE("tracking reply: garbled lines") {
  CHECK(error_of("") == "tracking reply at offset 0: missing final '\\n'");
  CHECK(error_of("1 ") == "tracking reply at offset 2: missing final '\\n'");
  CHECK(error_of("x1 \n") == "tracking reply at offset 0: expected a decimal length, got 'x1'");
  CHECK(error_of("1x\n") == "tracking reply at offset 1: expected ' ' after the length, got 'x'");
  CHECK(error_of(with_length("Targot glasses [0,0,0][1,0,0,0]\n")) ==
        "tracking reply at offset 3: expected 'MarkerPos' or 'Target', got 'Targot'");
  CHECK(error_of(with_length("#x Target glasses [0,0,0][1,0,0,0]\n")) ==
        "tracking reply at offset 4: expected a decimal id after '#', got 'x'");
  CHECK(error_of(with_length("#4294967296\n")) ==
        "tracking reply at offset 4: id 4294967296 exceeds 4294967295");
  CHECK(error_of(with_length("MarkerPos joy0 [0,0,0]x\n")) ==
        "tracking reply at offset 25: expected ' ' after MarkerPos 'joy0', got 'x'");
  CHECK(error_of(with_length("Target elbow [0,0,0][1,0,0,0]x\n")) ==
        "tracking reply at offset 32: expected ' ' after Target 'elbow', got 'x'");
  CHECK(error_of(with_length("MarkerPos joy0 [0,0,0]\nMarkerPos joy1 [0,0,0]\n")) ==
        "tracking reply at offset 25: unexpected '\\n' before the end of the line");
  const std::string control = with_length(std::string("MarkerPos \x01\n"));
  CHECK(error_of(control) ==
        "tracking reply at offset 13: expected a name ([A-Za-z0-9_]+) after MarkerPos, got byte "
        "0x01");
}

TEST_CASE("tracking reply: bad names") {
  CHECK(error_of(with_length("MarkerPos [0,0,0]\n")) ==
        "tracking reply at offset 13: expected a name ([A-Za-z0-9_]+) after MarkerPos, got '['");
  CHECK(error_of(with_length("Target gl-asses [0,0,0][1,0,0,0]\n")) ==
        "tracking reply at offset 12: expected '[' after Target name 'gl', got '-'");
  CHECK(error_of(with_length("MarkerPos" + std::string("[0,0,0]\n"))) ==
        "tracking reply at offset 12: expected ' ' after MarkerPos, got '['");
  const std::string long_name(65, 'n');
  CHECK(error_of(with_length("MarkerPos " + long_name + " [0,0,0]\n")) ==
        "tracking reply at offset 13: MarkerPos name of 65 bytes exceeds the limit of 64");
}

TEST_CASE("tracking reply: missing brackets and wrong component counts") {
  CHECK(error_of(with_length("MarkerPos joy0 x[0,0,0]\n")) ==
        "tracking reply at offset 18: expected '[' after MarkerPos name 'joy0', got 'x'");
  CHECK(
      error_of(with_length("Target glasses [0,0,0]1,0,0,0]\n")) ==
      "tracking reply at offset 25: expected '[' before the rotation of Target 'glasses', got '1'");
  CHECK(error_of(with_length("MarkerPos joy0 [0,0,0,0]\n")) ==
        "tracking reply at offset 24: expected ']' after component 3 of 3 in MarkerPos 'joy0', got "
        "','");
  CHECK(error_of(with_length("Target glasses [0,0][1,0,0,0]\n")) ==
        "tracking reply at offset 22: expected ',' after component 2 of 3 in Target 'glasses' "
        "position, got ']'");
  CHECK(error_of(with_length("Target glasses [0,0,0][1,0,0]\n")) ==
        "tracking reply at offset 31: expected ',' after component 3 of 4 in Target 'glasses' "
        "rotation, got ']'");
  CHECK(error_of(with_length("MarkerPos joy0 [0,0,0\n")) ==
        "tracking reply at offset 24: expected ']' after component 3 of 3 in MarkerPos 'joy0', got "
        "'\\n'");
}

TEST_CASE("tracking reply: bad numbers") {
  CHECK(
      error_of(with_length("MarkerPos joy0 [0,abc,0]\n")) ==
      "tracking reply at offset 21: expected a number (component 2 of 3) in MarkerPos 'joy0', got "
      "'abc'");
  CHECK(
      error_of(with_length("MarkerPos joy0 [0,1.5.2,0]\n")) ==
      "tracking reply at offset 21: expected a number (component 2 of 3) in MarkerPos 'joy0', got "
      "'1.5.2'");
  CHECK(
      error_of(with_length("MarkerPos joy0 [,0,0]\n")) ==
      "tracking reply at offset 19: expected a number (component 1 of 3) in MarkerPos 'joy0', got "
      "','");
  CHECK(
      error_of(with_length("MarkerPos joy0 [+1,0,0]\n")) ==
      "tracking reply at offset 19: expected a number (component 1 of 3) in MarkerPos 'joy0', got "
      "'+1'");
  CHECK(error_of(with_length("Target glasses [0,0,0][nan,0,0,0]\n")) ==
        "tracking reply at offset 26: number 'nan' (component 1 of 4) in Target 'glasses' rotation "
        "is not finite");
  CHECK(error_of(with_length("MarkerPos joy0 [1e999,0,0]\n")) ==
        "tracking reply at offset 19: number '1e999' (component 1 of 3) in MarkerPos 'joy0' is out "
        "of range");
  // Locale-independent: a decimal comma is never a number.
  CHECK(
      error_of(with_length("MarkerPos joy0 [0;5,0,0]\n")) ==
      "tracking reply at offset 19: expected a number (component 1 of 3) in MarkerPos 'joy0', got "
      "'0;5'");
}

TEST_CASE("tracking reply: limits on line length and record count") {
  TrackingLimits limits;
  limits.max_line_bytes = 32;
  auto r = parse_reply(with_length("Target glasses [0,1.7,0.5][1,0,0,0]\n"), limits);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "tracking reply: line of 39 bytes exceeds the limit of 32 bytes");
  TrackingLimits two;
  two.max_records = 2;
  auto s = parse_reply(with_length("MarkerPos a [0,0,0] MarkerPos b [0,0,0] MarkerPos c [0,0,0]\n"),
                       two);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().message() == "tracking reply at offset 43: more than 2 records");
  CHECK(s.error().where().offset() == 43u);
}

TEST_CASE("tracking reply: id matching between request and reply") {
  TrackingFrame f;
  CHECK(check_reply_id(f, std::nullopt).ok());
  CHECK(check_reply_id(f, 8u).error().message() == "tracking reply has no id, request had #8");
  f.id = 7;
  CHECK(check_reply_id(f, 8u).error().message() ==
        "tracking reply id #7 does not match request #8");
  CHECK(check_reply_id(f, std::nullopt).error().message() ==
        "tracking reply carries id #7 but the request had none");
  CHECK(check_reply_id(f, 7u).ok());
}

TEST_CASE("tracking request: parse and write") {
  CHECK(parse_request("GET\n").value() == TrackingRequest{});
  CHECK(parse_request("GET 42\r\n")->id == 42u);
  CHECK(parse_request("GET 4294967295\n")->id == 4294967295u);
  CHECK(write_request({}) == "GET\n");
  CHECK(write_request({123u}) == "GET 123\n");
  CHECK(parse_request("PUT\n").error().message() ==
        "tracking request at offset 0: expected 'GET', got 'PUT'");
  CHECK(parse_request("GETX\n").error().message() ==
        "tracking request at offset 0: expected 'GET', got 'GETX'");
  CHECK(parse_request("GET x\n").error().message() ==
        "tracking request at offset 4: expected a decimal id after 'GET', got 'x'");
  CHECK(parse_request("GET 4294967296\n").error().message() ==
        "tracking request at offset 4: id 4294967296 exceeds 4294967295");
  CHECK(parse_request("GET 1 2\n").error().message() ==
        "tracking request at offset 6: expected the end of the line after the id, got '2'");
  CHECK(parse_request("GET").error().message() ==
        "tracking request at offset 3: missing final '\\n'");
  CHECK(parse_request(std::string(65, 'G')).error().message() ==
        "tracking request: line of 65 bytes exceeds the limit of 64 bytes");
}

TEST_CASE("tracking line reader: lines split at every byte position come out whole") {
  const std::string stream = "5 #1 \n" + std::string("GET 7\n") + "1 \n";
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    LineReader reader(64);
    std::string line;
    std::vector<std::string> lines;
    reader.feed(std::string_view(stream).substr(0, cut));
    while (reader.next(line) == LineReader::Status::line) lines.push_back(line);
    reader.feed(std::string_view(stream).substr(cut));
    while (reader.next(line) == LineReader::Status::line) lines.push_back(line);
    REQUIRE(lines == std::vector<std::string>{"5 #1 \n", "GET 7\n", "1 \n"});
    CHECK(reader.stream_offset() == stream.size());
  }
}

TEST_CASE("tracking line reader: an overlong line is dropped once, then reading resumes") {
  LineReader reader(8);
  std::string line;
  reader.feed("GET\n0123456789");
  REQUIRE(reader.next(line) == LineReader::Status::line);
  CHECK(line == "GET\n");
  REQUIRE(reader.next(line) == LineReader::Status::overlong);
  CHECK(line == "tracking line at stream byte 4 is longer than 8 bytes: dropped");
  CHECK(reader.next(line) == LineReader::Status::none);
  reader.feed("abcdef");  // still the same overlong line
  CHECK(reader.next(line) == LineReader::Status::none);
  reader.feed("xyz\nGET 1\n");
  REQUIRE(reader.next(line) == LineReader::Status::line);
  CHECK(line == "GET 1\n");
  CHECK(reader.next(line) == LineReader::Status::none);
  CHECK(reader.dropped_lines() == 1);
  CHECK(reader.stream_offset() == 30);
}

TEST_CASE(
    "tracking reply: seeded mutations never crash and every error names an offset inside the "
    "line") {
  TrackingFrame f;
  f.id = 99;
  f.glasses = TrackedPose{{0.125, 1.75, -0.5}, {0.5, 0.5, 0.5, 0.5}};
  f.joystick = TrackedPose{{0.25, 1.25, -0.75}, {1, 0, 0, 0}};
  f.buttons = JoystickButtons{0.5, true, false, false, true};
  f.other_markers.push_back({"m", {1, 2, 3}});
  const std::string good = write_reply(f).value();
  const std::string alphabet = "0123456789.,-+[]# eE\n\rTargetMarkerPosjoy0glasses\t\x01\xff";
  imc::base::Rng rng(12345);
  auto next = [&rng] { return rng.next64(); };
  int parsed = 0, rejected = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string line = good;
    const int edits = 1 + static_cast<int>(next() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = next() % (line.size() + 1);
      const char c = alphabet[next() % alphabet.size()];
      switch (next() % 3) {
        case 0:
          if (at < line.size()) line[at] = c;
          break;
        case 1:
          line.insert(line.begin() + static_cast<std::ptrdiff_t>(at), c);
          break;
        default:
          if (at < line.size()) line.erase(at, 1);
          break;
      }
    }
    auto r = parse_reply(line);
    if (r.ok()) {
      ++parsed;
      // Whatever parsed writes back to a line that parses to the same frame.
      auto again = parse_reply(write_reply(r.value()).value());
      REQUIRE(again.ok());
      CHECK(again.value() == r.value());
    } else {
      ++rejected;
      CHECK(r.error().where().offset().value_or(0) <= line.size());
      CHECK(r.error().message().rfind("tracking reply", 0) == 0);
    }
  }
  CHECK(parsed > 0);  // length-preserving digit swaps still parse
  CHECK(rejected > 10000);
}
