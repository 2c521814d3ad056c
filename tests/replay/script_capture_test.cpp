// Captures recorded from tracksim scripts: one event per tick with the script's reply
// (or a timeout where it drops the reply), and the input chain over them.
#include <doctest/doctest.h>

#include "protocol/tracking.h"
#include "replay/input_chain.h"
#include "replay/script_capture.h"

using namespace imc::record;
using namespace imc::replay;
namespace p = imc::protocol;

namespace {

const char* kScript =
    "imc-tracksim-script 1\n"
    "seed 7\n"
    "noise tremor 2 tracking 1\n"
    "glasses 0 pos 0 1.7 0.6\n"
    "glasses 4 pos 0 1.7 -0.2 ypr 180 -10 0 smooth\n"
    "joystick 0 pos 0.2 1.3 0.3\n"
    "joystick 4 pos -0.2 1.3 -0.5\n"
    "trigger 1 0\n"
    "trigger 1.2 1\n"
    "press 3 cursor_up\n"
    "drop reply 0.05\n";

imc::tracksim::TrackSimScript script() {
  auto r = imc::tracksim::TrackSimScript::parse(kScript, "test.track");
  REQUIRE(r.ok());
  return r.value();
}

}  // namespace

TEST_CASE("script capture: one event per tick, the script's reply or a timeout") {
  const imc::tracksim::TrackSimScript s = script();
  CaptureInfo info;
  info.tracking_rate_hz = 50;
  auto c = capture_from_script(s, info, 4.0);
  REQUIRE(c.ok());
  const Capture& capture = c.value();
  REQUIRE(capture.events.size() == 200);
  std::size_t timeouts = 0;
  for (std::size_t i = 0; i < capture.events.size(); ++i) {
    const InputEvent& e = capture.events[i];
    CHECK(e.time_us == i * 20000);
    const p::SimSample sample = s.sample(static_cast<double>(i) / 50.0);
    if (sample.skip_reply) {
      CHECK(e.kind == EventKind::tracking_timeout);
      ++timeouts;
    } else {
      REQUIRE(e.kind == EventKind::tracking_reply);
      const auto parsed = p::parse_reply(e.reply);
      REQUIRE(parsed.ok());
      CHECK(parsed.value() == sample.frame);
    }
  }
  CHECK(timeouts > 0);  // 5 % of 200 ticks
  CHECK(timeouts < 40);
}

TEST_CASE("input chain: a changed reply changes the chain from that event on, not before") {
  auto c = capture_from_script(script(), CaptureInfo{}, 2.0);
  REQUIRE(c.ok());
  Capture changed = c.value();
  std::size_t at = 60;
  while (changed.events[at].kind != EventKind::tracking_reply) ++at;
  // The first decimal of the first coordinate changes: same length, a value 0.1 away.
  std::string& line = changed.events[at].reply;
  const std::size_t dot = line.find('.', line.find('['));
  REQUIRE(dot != std::string::npos);
  line[dot + 1] = line[dot + 1] == '9' ? '0' : static_cast<char>(line[dot + 1] + 1);
  REQUIRE(p::parse_reply(line).ok());

  const auto a = input_chain(c.value());
  const auto b = input_chain(changed);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < at; ++i) CHECK(a[i].hash == b[i].hash);
  for (std::size_t i = at; i < a.size(); ++i) CHECK(a[i].hash != b[i].hash);
}

TEST_CASE("input chain: a malformed reply is marked and still chained") {
  auto c = capture_from_script(script(), CaptureInfo{}, 1.0);
  REQUIRE(c.ok());
  Capture bad = c.value();
  bad.events[10].kind = EventKind::tracking_reply;
  bad.events[10].reply = "5 junk\n";
  const auto chain = input_chain(bad);
  CHECK(chain[10].malformed);
  CHECK_FALSE(chain[9].malformed);
  CHECK(chain[10].hash != input_chain(c.value())[10].hash);
}
