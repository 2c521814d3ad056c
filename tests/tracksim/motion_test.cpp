// What imc-tracksim serves: scripts and recordings as one sample source, the served
// clock (from the start or from the first request, the end reported once) and --dump's
// batches (the same bytes however the ticks are cut).
#include "tracksim/motion.h"

#include <doctest/doctest.h>

#include <string>

#include "tracksim/script.h"

using namespace imc::protocol;
using namespace imc::tracksim;

namespace {

const std::string kScript =
    "imc-tracksim-script 1\nglasses 0 pos 0 1.6 0\nglasses 2 pos 1 1.6 -1 ypr 30 0 0\n"
    "joystick 0 pos 0.2 1.2 0\ntrigger 0 0\ntrigger 1 1\n";

}  // namespace

TEST_CASE("motion: a script and its dump as a recording serve the same frames") {
  auto script = parse_motion(MotionKind::script, kScript, "s.track");
  REQUIRE_MESSAGE(script.ok(), script.error());
  CHECK(script->length_s == 2.0);
  std::string dump;
  dump_motion(script->source, 50, 2.0, [&](std::string_view lines) { dump.append(lines); });
  auto rec = parse_motion(MotionKind::recording, dump, "s.rec");
  REQUIRE_MESSAGE(rec.ok(), rec.error());
  CHECK(rec->length_s == 99 / 50.0);  // the last tick dumped
  for (int i = 0; i < 100; ++i)
    CHECK(rec->source(i / 50.0).frame == script->source(i / 50.0).frame);
}

TEST_CASE("motion: parse errors are the parser's, with the name and line") {
  CHECK(parse_motion(MotionKind::script, "imc-tracksim-script 1\ntrigger 0 2\n", "a.track")
            .error()
            .message() == "a.track:2: trigger value 2 is outside 0..1");
  CHECK(parse_motion(MotionKind::recording, "# nothing\n", "r.rec").error().message() ==
        "r.rec: the recording holds no reply");
}

TEST_CASE("motion: --dump's batches give the bytes of one dump_lines call") {
  auto script = TrackSimScript::parse(kScript, "s.track");
  REQUIRE(script.ok());
  const SampleSource source = [&](double t) { return script->sample(t); };
  const std::string whole = dump_lines(source, 100, 0, 250);
  for (std::uint64_t batch : {1u, 7u, 100u, 1000u}) {
    std::string cut;
    int calls = 0;
    dump_motion(
        source, 100, 2.5,
        [&](std::string_view lines) {
          cut.append(lines);
          ++calls;
        },
        batch);
    CHECK(cut == whole);
    CHECK(calls == static_cast<int>((250 + batch - 1) / batch));
  }
  int calls = 0;
  dump_motion(source, 100, 0.0, [&](std::string_view) { ++calls; });
  CHECK(calls == 0);
}

TEST_CASE("motion: the served clock starts at 0 or at the first request, the end once") {
  auto script = parse_motion(MotionKind::script, kScript, "s.track");
  REQUIRE(script.ok());
  int ends = 0;
  const SampleSource from_start =
      served_motion(script->source, script->length_s, false, [&] { ++ends; });
  CHECK(from_start(1.5).frame == script->source(1.5).frame);
  CHECK(ends == 0);
  CHECK(from_start(2.0).frame == script->source(2.0).frame);
  CHECK(from_start(3.0).frame == script->source(3.0).frame);
  CHECK(ends == 1);

  ends = 0;
  const SampleSource from_first =
      served_motion(script->source, script->length_s, true, [&] { ++ends; });
  CHECK(from_first(10.0).frame == script->source(0.0).frame);  // the first request is t = 0
  CHECK(from_first(11.0).frame == script->source(1.0).frame);
  CHECK(ends == 0);
  CHECK(from_first(12.5).frame == script->source(2.5).frame);
  CHECK(from_first(20.0).frame == script->source(10.0).frame);
  CHECK(ends == 1);
  // No callback: nothing to call.
  const SampleSource quiet = served_motion(script->source, 0.0, false, {});
  CHECK(quiet(0.0).frame == script->source(0.0).frame);
}
