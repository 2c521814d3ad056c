// Recorded tracking streams for imc-tracksim: parse errors and playback by time.
#include "tracksim/recording.h"

#include <doctest/doctest.h>

#include <string>

using namespace imc::protocol;
using namespace imc::tracksim;

TEST_CASE("tracksim recording: playback holds the latest reply at or before t") {
  const std::string text =
      "# captured with imc-tracksim --dump\n"
      "0 34 Target glasses [0,1.5,0][1,0,0,0]\n"
      "\n"
      "0.5 #12 Target glasses [0.5,1.5,0][1,0,0,0]\n";  // no length field: rejected below
  CHECK(TrackingRecording::parse(text, "r.rec").error().message() ==
        "r.rec:4: tracking reply at offset 0: expected a decimal length, got '#12'");

  const std::string good =
      "0 34 Target glasses [0,1.5,0][1,0,0,0]\n"
      "0.5 40 #12 Target glasses [0.5,1.5,0][1,0,0,0]\n"
      "0.5 23 MarkerPos joy0 [1,0,0]\n"
      "2 1 ";  // the last line may lack its '\n'
  auto r = TrackingRecording::parse(good, "r.rec");
  REQUIRE_MESSAGE(r.ok(), r.error());
  const TrackingRecording& rec = r.value();
  CHECK(rec.size() == 4);
  CHECK(rec.duration_s() == 2);
  CHECK(rec.sample(-1).frame.glasses->position[0] == 0);
  CHECK(rec.sample(0.25).frame.glasses->position[0] == 0);
  const TrackingFrame at_half = rec.sample(0.5).frame;  // the later of two lines at 0.5 s
  CHECK_FALSE(at_half.glasses);
  CHECK(at_half.buttons->trigger == 1);
  CHECK_FALSE(rec.sample(0.5).skip_reply);
  CHECK_FALSE(rec.sample(1).frame.id);  // ids are the server's to fill in
  CHECK(rec.sample(9).frame == TrackingFrame{});
}

TEST_CASE("tracksim recording: errors name the line") {
  CHECK(TrackingRecording::parse("x 1 \n", "r.rec").error().message() ==
        "r.rec:1: expected a time in seconds (>= 0), got 'x'");
  CHECK(TrackingRecording::parse("-1 1 \n", "r.rec").error().message() ==
        "r.rec:1: expected a time in seconds (>= 0), got '-1'");
  CHECK(TrackingRecording::parse("1 1 \n0.5 1 \n", "r.rec").error().message() ==
        "r.rec:2: time 0.5 s comes before the previous line's");
  CHECK(TrackingRecording::parse("1\n", "r.rec").error().message() ==
        "r.rec:1: expected a tracking reply after the time, got the end of the line");
  CHECK(TrackingRecording::parse("1 5 \n", "r.rec").error().message() ==
        "r.rec:1: tracking reply: length field says 5 bytes, line has 1");
  CHECK(TrackingRecording::parse("# nothing\n", "r.rec").error().message() ==
        "r.rec: the recording holds no reply");
  RecordingLimits one;
  one.max_entries = 1;
  CHECK(TrackingRecording::parse("0 1 \n1 1 \n", "r.rec", one).error().message() ==
        "r.rec:2: more than 1 replies");
  RecordingLimits tiny;
  tiny.max_bytes = 3;
  CHECK(TrackingRecording::parse("0 1 \n", "r.rec", tiny).error().message() ==
        "r.rec: recording of 5 bytes exceeds the limit of 3 bytes");
}

TEST_CASE("tracksim recording: a dump of a script plays back as the script") {
  auto s = TrackSimScript::parse(
      "imc-tracksim-script 1\nglasses 0 pos 0 1.6 0\nglasses 1 pos 1 1.6 -1 ypr 30 0 0\n"
      "joystick 0 pos 0.2 1.2 0\ntrigger 0 0\ntrigger 1 1\n",
      "s.track");
  REQUIRE(s.ok());
  const std::string dump = dump_lines(s.value(), 50, 60);
  auto r = TrackingRecording::parse(dump, "dump.rec");
  REQUIRE_MESSAGE(r.ok(), r.error());
  CHECK(r->size() == 60);
  for (int i = 0; i < 60; ++i) CHECK(r->sample(i / 50.0).frame == s->sample(i / 50.0).frame);
}
