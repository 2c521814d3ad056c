// ART DTrack's ASCII output: the parser per line kind (exact error texts), skipping of
// malformed lines, and the writer's round trip.
#include "protocol/dtrack.h"

#include <doctest/doctest.h>

#include <limits>
#include <string>

#include "base/rng.h"

using namespace imc::protocol;

namespace {

// A datagram as a DTrack2 system sends it (frame counter, timestamp, one Flystick, two
// bodies, no markers), lines ended by "\r\n".
const std::string kReal =
    "fr 518169\r\n"
    "ts 30331.359222\r\n"
    "6dcal 3\r\n"
    "6df2 1 1 [0 1.000 6 2][-48.603 -122.146 -389.220][0.175884 0.118374 -0.977268 0.887803 "
    "0.409816 0.209422 0.425290 -0.904455 -0.033013][5 0.00 -1.00]\r\n"
    "6d 2 [0 1.000][-475.292 -567.632 -53.704 135.5743 5.7618 -3.3069][0.993291 0.111352 "
    "0.031199 0.057393 -0.708916 0.702954 0.100393 -0.696447 -0.710551] [45 0.950][-5.026 "
    "695.186 763.716 -7.7879 -10.9331 -3.3467][0.980175 -0.032183 0.195503 0.057318 0.990587 "
    "-0.124306 -0.189662 0.133047 0.972793]\r\n"
    "3d 0\r\n";

DtrackDatagram parsed(const std::string& d) {
  auto r = parse_dtrack(d);
  REQUIRE(r.ok());
  return std::move(r).value();
}

// The one skipped line's error text.
std::string error_of(const std::string& d) {
  const DtrackDatagram p = parsed(d);
  REQUIRE(p.skipped_lines.size() == 1);
  return p.skipped_lines[0].message();
}

}  // namespace

TEST_CASE("dtrack: a real datagram parses into every field") {
  const DtrackDatagram p = parsed(kReal);
  CHECK(p.skipped_lines.empty());
  const DtrackFrame& f = p.frame;
  CHECK(f.frame_counter == 518169u);
  CHECK(f.timestamp_s == 30331.359222);
  CHECK(f.calibrated_bodies == 3u);
  REQUIRE(f.bodies);
  REQUIRE(f.bodies->size() == 2);
  const DtrackBody& b0 = (*f.bodies)[0];
  CHECK(b0.id == 0);
  CHECK(b0.quality == 1.0);
  CHECK(b0.position_mm == DtrackVec3{-475.292, -567.632, -53.704});
  CHECK(b0.angles_deg == DtrackVec3{135.5743, 5.7618, -3.3069});
  CHECK(b0.rotation == DtrackRotation{0.993291, 0.111352, 0.031199, 0.057393, -0.708916, 0.702954,
                                      0.100393, -0.696447, -0.710551});
  REQUIRE(f.find_body(45));
  CHECK(f.find_body(45)->quality == 0.95);
  CHECK(f.find_body(1) == nullptr);
  REQUIRE(f.flysticks);
  CHECK(f.flysticks->calibrated == 1);
  REQUIRE(f.flysticks->sticks.size() == 1);
  const DtrackFlystick& s = f.flysticks->sticks[0];
  CHECK(s.id == 0);
  CHECK(s.button_count == 6);
  CHECK(s.button_words == std::vector<std::uint32_t>{5});
  CHECK(s.button(0));
  CHECK_FALSE(s.button(1));
  CHECK(s.button(2));
  CHECK_FALSE(s.button(6));  // beyond button_count
  CHECK(s.joystick == std::vector<double>{0.0, -1.0});
  CHECK(s.position_mm == DtrackVec3{-48.603, -122.146, -389.22});
  REQUIRE(f.markers);
  CHECK(f.markers->empty());
  CHECK(f.ignored.empty());
}

TEST_CASE("dtrack: line endings, NULs, blank lines, blanks between blocks") {
  const DtrackDatagram p =
      parsed(std::string("fr 7\n\n  \nts 1.5\r\n6d 1 [ 3  0.5 ] [1 2 3] [1 0 0 0 1 0 0 0 1]\n"
                         "3d 1 [2 1][4 5 6]") +
             std::string("\0\0", 2));
  CHECK(p.skipped_lines.empty());
  CHECK(p.frame.frame_counter == 7u);
  CHECK(p.frame.timestamp_s == 1.5);
  REQUIRE(p.frame.bodies);
  REQUIRE(p.frame.bodies->size() == 1);
  CHECK((*p.frame.bodies)[0].id == 3);
  CHECK((*p.frame.bodies)[0].quality == 0.5);
  CHECK_FALSE((*p.frame.bodies)[0].angles_deg);  // 3 position values: no angles
  REQUIRE(p.frame.markers);
  CHECK(p.frame.markers->at(0) == DtrackMarker{2, 1.0, {4, 5, 6}});
  const DtrackDatagram empty = parsed("");
  CHECK(empty.frame == DtrackFrame{});
  CHECK(empty.skipped_lines.empty());
}

TEST_CASE("dtrack: other line kinds are ignored by name") {
  const DtrackDatagram p = parsed(
      "fr 1\r\nts2 1738838695 120802 005450\r\n6dmt2 1 1 [0 -1.000 1 0.000][1 2 3][1 0 0 0 1 0 0 "
      "0 1][0][0 0 0 0 0 0]\r\n6dmtr 0 0\r\ngl 0 \r\nglcal 0\r\nst 1 [x]\r\n6dj 0 0\r\n");
  CHECK(p.skipped_lines.empty());
  CHECK(p.frame.ignored ==
        std::vector<std::string>{"ts2", "6dmt2", "6dmtr", "gl", "glcal", "st", "6dj"});
  CHECK_FALSE(p.frame.bodies);
  CHECK_FALSE(p.frame.flysticks);
}

TEST_CASE("dtrack fr: exact errors") {
  CHECK(error_of("fr x\n") ==
        "dtrack fr line (no frame counter) at offset 3: expected an unsigned 32-bit frame "
        "counter, got 'x'");
  CHECK(error_of("fr -1\n") ==
        "dtrack fr line (no frame counter) at offset 3: expected an unsigned 32-bit frame "
        "counter, got '-1'");
  CHECK(error_of("fr 4294967296\n") ==
        "dtrack fr line (no frame counter) at offset 3: expected an unsigned 32-bit frame "
        "counter, got '4294967296'");
  CHECK(error_of("fr\n") ==
        "dtrack fr line (no frame counter) at offset 2: expected ' ' before the frame counter, "
        "got the end of the line");
  CHECK(error_of("fr 12 13\n") ==
        "dtrack fr line (no frame counter) at offset 6: expected the end of the line, got '13'");
  CHECK(error_of("fr 12\nfr 13\n") ==
        "dtrack fr line (frame 12) at offset 6: a second fr line in the datagram (the first "
        "counts)");
  // The frame counter names the frame also in the errors of the lines before it.
  CHECK(error_of("6dcal x\nfr 99\n") ==
        "dtrack 6dcal line (frame 99) at offset 6: expected an unsigned 32-bit number of "
        "calibrated bodies, got 'x'");
}

TEST_CASE("dtrack ts: exact errors") {
  CHECK(error_of("fr 5\nts abc\n") ==
        "dtrack ts line (frame 5) at offset 8: expected the timestamp in seconds, got 'abc'");
  CHECK(error_of("fr 5\nts -1.5\n") ==
        "dtrack ts line (frame 5) at offset 8: timestamp '-1.5' is negative");
  CHECK(error_of("fr 5\nts inf\n") ==
        "dtrack ts line (frame 5) at offset 8: expected the timestamp in seconds, got 'inf'");
  CHECK(error_of("fr 5\nts\n") ==
        "dtrack ts line (frame 5) at offset 7: expected ' ' before the timestamp, got the end of "
        "the line");
}

TEST_CASE("dtrack 6d: exact errors") {
  const std::string fr = "fr 1832\r\n";  // 9 bytes: the 6d line starts at offset 9
  const std::string rot = "[1 0 0 0 1 0 0 0 1]";
  CHECK(error_of(fr + "6d x\r\n") ==
        "dtrack 6d line (frame 1832) at offset 12: expected an unsigned 32-bit body count, got "
        "'x'");
  CHECK(error_of(fr + "6d 300\r\n") ==
        "dtrack 6d line (frame 1832) at offset 12: body count 300 exceeds the limit of 256");
  CHECK(parsed(fr + "6d 300\r\n").skipped_lines[0].kind() == imc::base::ErrorKind::over_limit);
  CHECK(error_of(fr + "6d 2 [0 1][1 2 3]" + rot + "\r\n") ==
        "dtrack 6d line (frame 1832) at offset 45: expected '[' before the id and quality of "
        "body 2 of 2, got the end of the line");
  CHECK(error_of(fr + "6d 1 [0 1 3][1 2 3]" + rot + "\r\n") ==
        "dtrack 6d line (frame 1832) at offset 14: expected 2 values in the id and quality of "
        "body 1 of 1, got 3");
  CHECK(error_of(fr + "6d 1 [0 q][1 2 3]" + rot + "\r\n") ==
        "dtrack 6d line (frame 1832) at offset 17: expected a number for the quality of body 1 "
        "of 1, got 'q'");
  CHECK(error_of(fr + "6d 1 [-1 1][1 2 3]" + rot + "\r\n") ==
        "dtrack 6d line (frame 1832) at offset 15: expected an unsigned 32-bit id of body 1 of "
        "1, got '-1'");
  CHECK(error_of(fr + "6d 1 [0 1][1 2 3 4]" + rot + "\r\n") ==
        "dtrack 6d line (frame 1832) at offset 19: expected 3 or 6 values in the position of "
        "body 1 of 1, got 4");
  CHECK(error_of(fr + "6d 1 [0 1][1 2 1e999]" + rot + "\r\n") ==
        "dtrack 6d line (frame 1832) at offset 24: number '1e999' for the position z of body 1 "
        "of 1 is out of range");
  CHECK(error_of(fr + "6d 1 [0 1][1 2 3 4 5 nan]" + rot + "\r\n") ==
        "dtrack 6d line (frame 1832) at offset 30: number 'nan' for the angle phi of body 1 of 1 "
        "is not finite");
  CHECK(error_of(fr + "6d 1 [0 1][1 2 3][1 0 0 0 1 0 0 0]\r\n") ==
        "dtrack 6d line (frame 1832) at offset 26: expected 9 values in the rotation of body 1 "
        "of 1, got 8");
  CHECK(error_of(fr + "6d 1 [0 1][1 2 3][1 0 0 0 1 0 0 0 x]\r\n") ==
        "dtrack 6d line (frame 1832) at offset 43: expected a number for the rotation b8 of "
        "body 1 of 1, got 'x'");
  CHECK(error_of(fr + "6d 1 [0 1][1 2 3][1 0 0 0 1 0 0 0 1\r\n") ==
        "dtrack 6d line (frame 1832) at offset 44: expected ']' to close the rotation of body 1 "
        "of 1, got the end of the line");
  CHECK(error_of(fr + "6d 1 [0 1][1 2 3]" + rot + " junk\r\n") ==
        "dtrack 6d line (frame 1832) at offset 46: expected the end of the line, got 'junk'");
  CHECK(error_of(fr + "6d 0 [0 1]\r\n") ==
        "dtrack 6d line (frame 1832) at offset 14: expected the end of the line, got '['");
}

TEST_CASE("dtrack 6df2: exact errors") {
  const std::string fr = "fr 7\n";  // 5 bytes
  const std::string pose = "[1 2 3][1 0 0 0 1 0 0 0 1]";
  CHECK(error_of(fr + "6df2 1\n") ==
        "dtrack 6df2 line (frame 7) at offset 11: expected ' ' before the Flystick count, got "
        "the end of the line");
  CHECK(error_of(fr + "6df2 1 1 [0 1 6][1 2 3]\n") ==
        "dtrack 6df2 line (frame 7) at offset 14: expected 4 values in the id, quality, button "
        "and axis counts of Flystick 1 of 1, got 3");
  CHECK(error_of(fr + "6df2 1 1 [0 1 300 2]" + pose + "[0 0 0]\n") ==
        "dtrack 6df2 line (frame 7) at offset 19: button count 300 of Flystick 1 of 1 exceeds "
        "the limit of 256");
  CHECK(error_of(fr + "6df2 1 1 [0 1 6 33]" + pose + "[0]\n") ==
        "dtrack 6df2 line (frame 7) at offset 21: axis count 33 of Flystick 1 of 1 exceeds the "
        "limit of 32");
  CHECK(error_of(fr + "6df2 1 1 [0 1 6 2]" + pose + "[0 0]\n") ==
        "dtrack 6df2 line (frame 7) at offset 49: expected 1 button word(s) and 2 axis value(s) "
        "in the buttons and joystick of Flystick 1 of 1, got 2 values");
  CHECK(error_of(fr + "6df2 1 1 [0 1 6 2]" + pose + "[x 0 0]\n") ==
        "dtrack 6df2 line (frame 7) at offset 50: expected a 32-bit button word 1 of Flystick 1 "
        "of 1, got 'x'");
  CHECK(error_of(fr + "6df2 1 1 [0 1 6 2]" + pose + "[1 0 y]\n") ==
        "dtrack 6df2 line (frame 7) at offset 54: expected a number for the axis 1 of Flystick 1 "
        "of 1, got 'y'");
  CHECK(
      error_of(fr + "6df2 1 1 [0 1 6 2][1 2]" + std::string("[1 0 0 0 1 0 0 0 1]") + "[0 0 0]\n") ==
      "dtrack 6df2 line (frame 7) at offset 23: expected 3 values in the position of Flystick "
      "1 of 1, got 2");
  // A button word with bit 31 set reads both as DTrack's signed print and as unsigned.
  const DtrackDatagram s = parsed(fr + "6df2 1 1 [0 -1 32 0]" + pose + "[-2147483648]\n");
  REQUIRE(s.skipped_lines.empty());
  CHECK(s.frame.flysticks->sticks[0].button_words == std::vector<std::uint32_t>{0x80000000u});
  CHECK(s.frame.flysticks->sticks[0].button(31));
  CHECK(s.frame.flysticks->sticks[0].quality == -1.0);
  const DtrackDatagram u = parsed(fr + "6df2 1 1 [0 1 40 0]" + pose + "[2147483648 255]\n");
  REQUIRE(u.skipped_lines.empty());
  CHECK(u.frame.flysticks->sticks[0].button(31));
  CHECK(u.frame.flysticks->sticks[0].button(39));
}

TEST_CASE("dtrack 3d and 6dcal: exact errors") {
  CHECK(error_of("fr 3\n3d 1 [0 1][1 2]\n") ==
        "dtrack 3d line (frame 3) at offset 15: expected 3 values in the position of marker 1 of "
        "1, got 2");
  CHECK(error_of("fr 3\n3d 2 [0 1][1 2 3]\n") ==
        "dtrack 3d line (frame 3) at offset 22: expected '[' before the id and quality of marker "
        "2 of 2, got the end of the line");
  CHECK(error_of("fr 3\n6dcal 2 3\n") ==
        "dtrack 6dcal line (frame 3) at offset 13: expected the end of the line, got '3'");
}

TEST_CASE("dtrack: malformed kinds, and lines skipped whole while the others stay") {
  CHECK(error_of("fr 3\n[0 1]\n") ==
        "dtrack line (frame 3) at offset 5: expected a line kind ([A-Za-z0-9_]+), got '[0'");
  CHECK(error_of("fr 3\n6d[0 1]\n") ==
        "dtrack line (frame 3) at offset 7: expected ' ' after the line kind '6d', got '['");
  CHECK(error_of("fr 3\n" + std::string(40, 'k') + " 1\n") ==
        "dtrack line (frame 3) at offset 5: line kind of 40 bytes exceeds the limit of 32");
  CHECK(error_of(std::string("fr 3\n\x01\x02\n", 8)) ==
        "dtrack line (frame 3) at offset 5: expected a line kind ([A-Za-z0-9_]+), got "
        "'\\x01\\x02'");
  // A broken 6d line loses only itself: the Flystick, the timestamp and the markers stay.
  const DtrackDatagram p = parsed(
      "fr 9\nts 2\n6df2 1 1 [0 1 0 0][1 2 3][1 0 0 0 1 0 0 0 1][]\n6d 1 [0 1][1 2]\n"
      "3d 0\n6d 0\n");
  REQUIRE(p.skipped_lines.size() == 2);
  CHECK(p.skipped_lines[0].message() ==
        "dtrack 6d line (frame 9) at offset 67: expected 3 or 6 values in the position of body 1 "
        "of 1, got 2");
  CHECK(p.skipped_lines[1].message() ==
        "dtrack 6d line (frame 9) at offset 78: a second 6d line in the datagram (the first "
        "counts)");
  CHECK_FALSE(p.frame.bodies);
  CHECK(p.frame.flysticks);
  CHECK(p.frame.timestamp_s == 2.0);
  CHECK(p.frame.markers);
}

TEST_CASE("dtrack: a datagram over the limit is refused whole") {
  DtrackLimits limits;
  limits.max_datagram_bytes = 16;
  auto r = parse_dtrack("fr 1\nts 0.123456789\n", limits);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "dtrack datagram: size 20 exceeds max 16");
}

TEST_CASE("dtrack writer: the real datagram's frame writes back to itself") {
  const DtrackFrame f = parsed(kReal).frame;
  auto written = write_dtrack(f);
  REQUIRE(written.ok());
  CHECK(written.value().rfind("fr 518169\r\nts 30331.359222\r\n6dcal 3\r\n6df2 1 1 [0 1 6 2]", 0) ==
        0);
  CHECK(parsed(written.value()).frame == f);
}

TEST_CASE("dtrack writer: parse(write(x)) == x for random frames") {
  imc::base::Rng rng(20260314);
  auto uniform = [&] { return static_cast<double>(rng.next64() >> 11) * 0x1.0p-53; };
  auto number = [&] {
    const double scale = uniform() < 0.5 ? 1.0 : 4000.0;
    return (uniform() * 2.0 - 1.0) * scale;
  };
  for (int trial = 0; trial < 300; ++trial) {
    DtrackFrame f;
    if (uniform() < 0.9) f.frame_counter = static_cast<std::uint32_t>(rng.next64());
    if (uniform() < 0.8) f.timestamp_s = uniform() * 86400.0;
    if (uniform() < 0.7) f.calibrated_bodies = static_cast<std::uint32_t>(rng.next64() % 9);
    if (uniform() < 0.8) {
      f.bodies.emplace();
      const auto n = rng.next64() % 4;
      for (std::uint64_t i = 0; i < n; ++i) {
        DtrackBody b;
        b.id = static_cast<std::uint32_t>(rng.next64() % 100);
        b.quality = uniform() < 0.2 ? -1.0 : uniform();
        b.position_mm = {number(), number(), number()};
        if (uniform() < 0.5) b.angles_deg = DtrackVec3{number(), number(), number()};
        for (double& v : b.rotation) v = number();
        f.bodies->push_back(b);
      }
    }
    if (uniform() < 0.8) {
      f.flysticks.emplace();
      f.flysticks->calibrated = static_cast<std::uint32_t>(rng.next64() % 5);
      const auto n = rng.next64() % 3;
      for (std::uint64_t i = 0; i < n; ++i) {
        DtrackFlystick s;
        s.id = static_cast<std::uint32_t>(i);
        s.quality = uniform() < 0.3 ? -1.0 : uniform();
        s.button_count = static_cast<std::uint32_t>(rng.next64() % 70);
        for (std::uint32_t w = 0; w < (s.button_count + 31) / 32; ++w)
          s.button_words.push_back(static_cast<std::uint32_t>(rng.next64()));
        s.position_mm = {number(), number(), number()};
        for (double& v : s.rotation) v = number();
        const auto axes = rng.next64() % 4;
        for (std::uint64_t a = 0; a < axes; ++a) s.joystick.push_back(uniform() * 2 - 1);
        f.flysticks->sticks.push_back(s);
      }
    }
    if (uniform() < 0.5) {
      f.markers.emplace();
      const auto n = rng.next64() % 5;
      for (std::uint64_t i = 0; i < n; ++i)
        f.markers->push_back(
            {static_cast<std::uint32_t>(i), uniform(), {number(), number(), number()}});
    }
    auto written = write_dtrack(f);
    REQUIRE(written.ok());
    const DtrackDatagram back = parsed(written.value());
    CHECK(back.skipped_lines.empty());
    CHECK(back.frame == f);
  }
}

TEST_CASE("dtrack writer: refuses what it cannot write") {
  DtrackFrame f;
  f.flysticks.emplace();
  DtrackFlystick s;
  s.button_count = 33;
  s.button_words = {1};
  f.flysticks->sticks.push_back(s);
  auto r = write_dtrack(f);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "dtrack writer: Flystick 1: 1 button word(s) for 33 buttons");
  DtrackFrame g;
  g.bodies = std::vector<DtrackBody>{DtrackBody{}};
  g.bodies->at(0).position_mm[1] = std::numeric_limits<double>::infinity();
  auto w = write_dtrack(g);
  REQUIRE_FALSE(w.ok());
  CHECK(w.error().message() == "dtrack writer: non-finite number in body 1");
}
