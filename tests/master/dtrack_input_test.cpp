// DtrackInput at the receiver level: datagrams fed in a chosen order (in order, lost,
// duplicated, reordered, wrapped, a DTrack restart, garbled) and what reaches the
// master: the times, the counters, the held poses and buttons, the recorded line.
#include "master/dtrack_input.h"

#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "master/input_frame.h"

using namespace imc;
using namespace imc::master;

namespace {

// A DTrack2 datagram: frame `fr`, the head (body 0) at x = fr mm unless `head_quality`
// says it is not tracked, Flystick 0 with `buttons` pressed.
std::string datagram(std::uint32_t fr, std::uint32_t buttons = 0, double head_quality = 1.0) {
  protocol::DtrackFrame f;
  f.frame_counter = fr;
  f.timestamp_s = fr / 60.0;
  protocol::DtrackBody head;
  head.quality = head_quality;
  head.position_mm = {static_cast<double>(fr), 1700.0, 500.0};
  if (head_quality < 0) head.rotation.fill(0.0);
  f.bodies = std::vector<protocol::DtrackBody>{head};
  protocol::DtrackFlystick wand;
  wand.button_count = 6;
  wand.button_words = {buttons};
  wand.position_mm = {200.0, 1300.0, 0.0};
  wand.joystick = {0.0, 0.0};
  f.flysticks = protocol::DtrackFlysticks{1, {wand}};
  auto text = protocol::write_dtrack(f);
  REQUIRE(text.ok());
  return text.value();
}

DtrackInputOptions options() {
  DtrackInputOptions o;
  o.frame_rate_hz = 50;  // 20000 us per frame
  return o;
}

// Feeds the datagrams; returns the verdicts.
std::vector<DtrackVerdict> feed_all(DtrackInput& in, const std::vector<std::uint32_t>& frames,
                                    std::vector<DtrackInputFrame>* accepted = nullptr) {
  std::vector<DtrackVerdict> v;
  for (const std::uint32_t fr : frames) {
    DtrackFeed r = in.feed(datagram(fr));
    v.push_back(r.verdict);
    if (r.input && accepted) accepted->push_back(*r.input);
  }
  return v;
}

constexpr auto A = DtrackVerdict::accepted;
constexpr auto L = DtrackVerdict::late;
constexpr auto D = DtrackVerdict::duplicate;

}  // namespace

TEST_CASE("dtrack input: frames in order are stamped (frame - first) x period") {
  DtrackInput in(options());
  CHECK(in.period_us() == 20000);
  std::vector<DtrackInputFrame> got;
  CHECK(feed_all(in, {1000, 1001, 1002}, &got) == std::vector<DtrackVerdict>{A, A, A});
  REQUIRE(got.size() == 3);
  CHECK(got[0].time_us == 0);
  CHECK(got[1].time_us == 20000);
  CHECK(got[2].time_us == 40000);
  CHECK(got[2].frame_counter == 1002);
  REQUIRE(got[2].frame.glasses);
  CHECK(got[2].frame.glasses->position == std::array<double, 3>{1.002, 1.7, 0.5});
  CHECK(in.stats().frames == 3);
  CHECK(in.stats().lost == 0);
  // The line is a thesis-protocol reply that parses back to the very frame.
  auto reparsed = protocol::parse_reply(got[2].line);
  REQUIRE(reparsed.ok());
  CHECK(reparsed.value() == got[2].frame);
}

TEST_CASE("dtrack input: lost datagrams are counted and the time keeps to the counter") {
  DtrackInput in(options());
  std::vector<DtrackInputFrame> got;
  CHECK(feed_all(in, {10, 11, 15, 16}, &got) == std::vector<DtrackVerdict>{A, A, A, A});
  CHECK(got[2].time_us == 5 * 20000);
  CHECK(in.stats().lost == 3);
}

TEST_CASE("dtrack input: duplicated and reordered datagrams are dropped and counted") {
  DtrackInput in(options());
  std::vector<DtrackInputFrame> got;
  // 3 arrives before 2 (2 is then late), 3 and 5 arrive twice, 4 after 5.
  CHECK(feed_all(in, {1, 3, 2, 3, 5, 4, 5, 6}, &got) ==
        std::vector<DtrackVerdict>{A, A, L, D, A, L, D, A});
  std::vector<std::uint32_t> order;
  for (const auto& f : got) order.push_back(f.frame_counter);
  CHECK(order == std::vector<std::uint32_t>{1, 3, 5, 6});
  CHECK(in.stats().late == 2);
  CHECK(in.stats().duplicates == 2);
  CHECK(in.stats().lost == 2);  // 2 and 4 never handed on
  // Times never go back.
  for (std::size_t i = 1; i < got.size(); ++i) CHECK(got[i].time_us > got[i - 1].time_us);
}

TEST_CASE("dtrack input: the frame counter wraps at 2^32") {
  DtrackInput in(options());
  std::vector<DtrackInputFrame> got;
  CHECK(feed_all(in, {4294967294u, 4294967295u, 0, 1, 4294967295u}, &got) ==
        std::vector<DtrackVerdict>{A, A, A, A, L});
  REQUIRE(got.size() == 4);
  CHECK(got[3].time_us == 3 * 20000);
  CHECK(in.stats().lost == 0);
}

TEST_CASE("dtrack input: a restart of DTrack, and a stray old datagram that is none") {
  DtrackInput in(options());  // restart after 100 frames (2 s at 50 Hz) back
  std::vector<DtrackInputFrame> got;
  // A stray datagram 4000 frames old is dropped as late; the stream goes on.
  CHECK(feed_all(in, {5000, 5001, 1000, 5002}, &got) == std::vector<DtrackVerdict>{A, A, L, A});
  CHECK(got.back().time_us == 2 * 20000);
  CHECK(in.stats().restarts == 0);
  // DTrack restarts at 3: the first frame is held back, the one that follows is taken
  // as the restart and the time goes on by one period.
  CHECK(feed_all(in, {3, 4, 5}, &got) == std::vector<DtrackVerdict>{L, A, A});
  CHECK(in.stats().restarts == 1);
  REQUIRE(got.size() == 5);
  CHECK(got[3].frame_counter == 4);
  CHECK(got[3].time_us == 3 * 20000);
  CHECK(got[4].time_us == 4 * 20000);
  CHECK(in.stats().late == 2);
}

TEST_CASE("dtrack input: garbled datagrams: no frame counter, a bad line, too large") {
  DtrackInput in(options());
  auto r = in.feed("ts 1.0\r\n6d 0\r\n");
  CHECK(r.verdict == DtrackVerdict::no_frame_counter);
  CHECK_FALSE(r.frame_counter);
  CHECK_FALSE(r.input);
  // A malformed 6d line: skipped and reported, the Flystick of the datagram still counts.
  r = in.feed("fr 7\r\n6d 1 [0 1][1 2]\r\n6df2 1 1 [0 1 6 2][1 2 3][1 0 0 0 1 0 0 0 1][1 0 0]\r\n");
  CHECK(r.verdict == DtrackVerdict::accepted);
  CHECK(r.frame_counter == 7u);
  REQUIRE(r.problems.size() == 1);
  CHECK(r.problems[0].message() ==
        "dtrack 6d line (frame 7) at offset 16: expected 3 or 6 values in the position of body 1 "
        "of 1, got 2");
  REQUIRE(r.input);
  CHECK_FALSE(r.input->frame.glasses);
  REQUIRE(r.input->frame.buttons);
  CHECK(r.input->frame.buttons->trigger == 1.0);
  r = in.feed(std::string(70000, ' '));
  CHECK(r.verdict == DtrackVerdict::refused);
  REQUIRE(r.problems.size() == 1);
  CHECK(r.problems[0].message() == "dtrack datagram: size 70000 exceeds max 65507");
  CHECK(in.stats().no_frame_counter == 1);
  CHECK(in.stats().malformed_lines == 1);
  CHECK(in.stats().refused == 1);
  CHECK(in.stats().frames == 1);
  CHECK(in.stats().datagrams == 3);
}

TEST_CASE("dtrack input: a head of quality -1 holds its last pose in the InputFrame") {
  DtrackInput in(options());
  InputAssembler assembler;
  auto first = in.feed(datagram(1, 0, 1.0));
  REQUIRE(first.input);
  const InputFrame a = assembler.from_tracking(first.input->frame, first.input->time_us);
  CHECK(a.glasses_tracked);
  auto lost = in.feed(datagram(2, 0, -1.0));
  REQUIRE(lost.input);
  CHECK_FALSE(lost.input->frame.glasses);
  const InputFrame b = assembler.from_tracking(lost.input->frame, lost.input->time_us);
  CHECK_FALSE(b.glasses_tracked);
  CHECK(b.glasses == a.glasses);
  CHECK(b.joystick_tracked);
  CHECK(in.stats().head_untracked == 1);
  // The InputFrame from the recorded line is the same (what a replay of the capture makes).
  InputAssembler replayed;
  (void)replayed.from_tracking(protocol::parse_reply(first.input->line).value(), 0);
  CHECK(replayed.from_tracking(protocol::parse_reply(lost.input->line).value(),
                               lost.input->time_us) == b);
}

TEST_CASE("dtrack input: the wand's buttons are held while its Flystick is missing") {
  DtrackInput in(options());
  auto pressed = in.feed(datagram(1, 0b1001));  // trigger and push in
  REQUIRE(pressed.input);
  CHECK(*pressed.input->frame.buttons == protocol::JoystickButtons{1.0, false, false, true, false});
  auto without = in.feed("fr 2\r\n6d 0\r\n");
  REQUIRE(without.input);
  CHECK(without.input->frame.buttons == pressed.input->frame.buttons);
  CHECK(in.stats().wand_untracked == 1);
  auto released = in.feed(datagram(3, 0));
  CHECK(*released.input->frame.buttons == protocol::JoystickButtons{});
  // Before the wand was ever seen the frame carries no buttons (all released).
  DtrackInput fresh(options());
  auto none = fresh.feed("fr 1\r\n6d 0\r\n");
  REQUIRE(none.input);
  CHECK_FALSE(none.input->frame.buttons);
}

TEST_CASE("dtrack input: the Flystick's undo and redo buttons are one tool use per press") {
  DtrackInputOptions o = options();
  o.mapping.buttons.undo = 5;
  o.mapping.buttons.redo = 2;  // also cursor up: both meanings count
  DtrackInput in(o);
  auto tools = [&](std::uint32_t fr, std::uint32_t buttons) {
    DtrackFeed r = in.feed(datagram(fr, buttons));
    REQUIRE(r.input);
    return r.input->tools;
  };
  using room::ToolId;
  using Tools = std::vector<ToolId>;
  CHECK(tools(1, 0) == Tools{});
  CHECK(tools(2, 1u << 5) == Tools{ToolId::undo});  // pressed
  CHECK(tools(3, 1u << 5) == Tools{});              // held: no repeat
  CHECK(tools(4, 0) == Tools{});
  CHECK(tools(5, 1u << 5) == Tools{ToolId::undo});  // pressed again
  // Undo held, redo pressed; then both released and pressed in one frame: undo first.
  CHECK(tools(6, (1u << 5) | (1u << 2)) == Tools{ToolId::redo});
  CHECK(tools(7, 0) == Tools{});
  CHECK(tools(8, (1u << 5) | (1u << 2)) == Tools{ToolId::undo, ToolId::redo});
  // While the Flystick is missing its buttons are held: no press when it comes back.
  DtrackFeed missing = in.feed("fr 9\r\n6d 0\r\n");
  REQUIRE(missing.input);
  CHECK(missing.input->tools.empty());
  CHECK(tools(10, (1u << 5) | (1u << 2)) == Tools{});
  // Unmapped (the default), the buttons are nothing.
  DtrackInput plain(options());
  for (std::uint32_t fr = 1; fr <= 3; ++fr) {
    DtrackFeed r = plain.feed(datagram(fr, fr % 2 == 0 ? 0x3Fu : 0u));
    REQUIRE(r.input);
    CHECK(r.input->tools.empty());
  }
}
