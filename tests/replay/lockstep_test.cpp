// The lockstep stream of a capture (record/lockstep.h), what imc-tracksim --capture
// serves to imc-master --lockstep in `imc-replay run --processes`: fed back to the
// master logic as tracking replies at their ticks it gives the very command log of the
// capture, joystick events included (they become the markers of the replies after them).
#include <doctest/doctest.h>

#include <algorithm>
#include <string>

#include "protocol/bytes.h"
#include "protocol/command.h"

#include "master/master_replay.h"
#include "record/file_io.h"
#include "record/lockstep.h"
#include "replay/script_capture.h"
#include "tracksim/script.h"

using namespace imc::record;
using namespace imc::replay;
using imc::master::MasterReplay;
using imc::master::run_master;

namespace {

// The first 20 s of the bundled pipe sketch, with dropped replies and timeouts.
Capture session() {
  auto text = read_file(std::string(IMC_SOURCE_DIR) + "/captures/pipe_sketch.track");
  REQUIRE(text.ok());
  auto script = imc::tracksim::TrackSimScript::parse(
      std::string(text.value().begin(), text.value().end()), "pipe_sketch.track");
  REQUIRE(script.ok());
  auto c = capture_from_script(script.value(), CaptureInfo{}, 20.0);
  REQUIRE(c.ok());
  return c.value();
}

// The capture the master sees through the lockstep link: each served reply, written
// and parsed again, at its tick's time.
Capture through_lockstep(const Capture& c) {
  auto replies = lockstep_replies(c);
  REQUIRE(replies.ok());
  Capture out;
  out.info = c.info;
  const std::uint64_t period = capture_period_us(c.info);
  for (const LockstepReply& r : replies.value()) {
    CHECK(r.frame.id == r.tick);
    auto line = imc::protocol::write_reply(r.frame);
    REQUIRE(line.ok());
    auto parsed = imc::protocol::parse_reply(line.value());
    REQUIRE(parsed.ok());
    CHECK(parsed.value() == r.frame);  // the wire loses nothing
    InputEvent e;
    e.time_us = r.tick * period;
    e.reply = line.value();
    out.events.push_back(e);
  }
  return out;
}

// seq, command name and post hash of every command the master made.
std::vector<std::string> chain(const Capture& c) {
  auto run = run_master(c);
  REQUIRE(run.ok());
  std::vector<std::string> out;
  for (const auto& e : run.value().log) {
    out.push_back(std::to_string(imc::protocol::sequence_number(e.command)) + " " +
                  std::string(imc::protocol::command_name(e.command)) + " " +
                  imc::protocol::hex64(e.post_hash));
  }
  return out;
}

void insert_joystick(Capture& c, std::uint64_t time_us, std::uint8_t button, float value) {
  InputEvent j;
  j.time_us = time_us;
  j.kind = EventKind::joystick;
  j.joystick.button = button;
  j.joystick.value = value;
  auto it = std::find_if(c.events.begin(), c.events.end(),
                         [&](const InputEvent& e) { return e.time_us > time_us; });
  c.events.insert(it, j);
}

// A real joystick takes over at 10 s (its buttons replace the markers from then on):
// a stroke with the trigger at 0.75 from 12.4 s to 17 s, pull out held 17.5 s - 18 s.
Capture joystick_session() {
  Capture c = session();
  insert_joystick(c, 10000000, 1, 0.0f);
  insert_joystick(c, 12400000, 1, 0.75f);
  insert_joystick(c, 17000000, 1, 0.0f);
  insert_joystick(c, 17500000, 2, 1.0f);
  insert_joystick(c, 18000000, 2, 0.0f);
  return c;
}

}  // namespace

TEST_CASE("lockstep: the served replies give the capture's command log") {
  const Capture c = session();
  std::size_t timeouts = 0;
  for (const InputEvent& e : c.events) timeouts += e.kind == EventKind::tracking_timeout;
  REQUIRE(timeouts > 0);  // the session drops replies: those ticks are skipped
  const auto expected = chain(c);
  REQUIRE(expected.size() > 50);
  CHECK(chain(through_lockstep(c)) == expected);
}

TEST_CASE("lockstep: joystick events become the markers of the replies after them") {
  const auto without = chain(session());
  Capture c = joystick_session();
  insert_joystick(c, 9000000, 9, 1.0f);  // no such button: ignored by both
  const auto with = chain(c);
  REQUIRE(with != without);  // the joystick changed the session
  CHECK(chain(through_lockstep(c)) == with);
}

TEST_CASE("lockstep: the reply for a tick is the first at or after it") {
  const Capture c = session();
  auto replies = lockstep_replies(c);
  REQUIRE(replies.ok());
  const auto& r = replies.value();
  REQUIRE(r.size() > 10);
  CHECK(lockstep_reply_at_or_after(r, 0) == &r[0]);
  // A skipped tick (a dropped reply) is answered with the next reply.
  for (std::size_t i = 1; i < r.size(); ++i) {
    if (r[i].tick == r[i - 1].tick + 1) continue;
    CHECK(lockstep_reply_at_or_after(r, r[i - 1].tick + 1) == &r[i]);
    break;
  }
  CHECK(lockstep_reply_at_or_after(r, r.back().tick) == &r.back());
  CHECK(lockstep_reply_at_or_after(r, r.back().tick + 1) == nullptr);
}

TEST_CASE("lockstep: a reply off the tracking period's grid is refused, naming the event") {
  Capture c = session();
  REQUIRE(c.events.size() > 3);
  c.events[3].time_us += 7;
  c.events[3].kind = EventKind::tracking_reply;
  c.events[3].reply = c.events[0].reply;
  REQUIRE(c.events[0].kind == EventKind::tracking_reply);
  auto r = lockstep_replies(c);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message().find("capture event 3") != std::string::npos);
  CHECK(r.error().message().find("a multiple of the tracking period 20000 us") !=
        std::string::npos);
}

// The joystick session above as a file, for the e2e test that runs it through the real
// programs (tests/replay/CMakeLists.txt: e2e_replay_processes_joystick, a fixture of it).
TEST_CASE("lockstep: write the joystick session for the process test") {
  Capture c = joystick_session();
  c.info.session_name = "pipe sketch, 20 s, a real joystick from 10 s";
  const std::string path = std::string(IMC_BINARY_DIR) + "/tests/joystick_session.capture";
  REQUIRE(write_file(path, encode_capture(c)).ok());
  const CaptureRead back = read_capture(read_file(path).value());
  CHECK(back.complete());
  CHECK(back.capture == c);
}
