// Audio cues through OpenAL Soft's loopback device: audible, panned towards the
// source, scaled by volume, silenced by mute; and no crash without a device.
#include "render/audio.h"

#include <cmath>

#include <doctest/doctest.h>

namespace imc::render {
namespace {

constexpr int kRate = 44100;

struct Channels {
  double left = 0.0, right = 0.0;  // RMS
};

Channels rms(const std::vector<float>& stereo) {
  Channels c;
  const std::size_t frames = stereo.size() / 2;
  for (std::size_t i = 0; i < frames; ++i) {
    c.left += double(stereo[2 * i]) * stereo[2 * i];
    c.right += double(stereo[2 * i + 1]) * stereo[2 * i + 1];
  }
  c.left = std::sqrt(c.left / double(frames));
  c.right = std::sqrt(c.right / double(frames));
  return c;
}

std::unique_ptr<Audio> loopback() {
  auto opened = Audio::open_loopback(kRate);
  REQUIRE_MESSAGE(opened.ok(), opened.error());
  std::unique_ptr<Audio> a = std::move(opened.value());
  Pose head;  // at the origin looking along -z: +x is to the right
  a->set_listener(head);
  a->set_volume(1.0f);
  return a;
}

Channels play_and_measure(Audio& a, Cue cue, glm::vec3 at) {
  a.play(cue, at);
  return rms(a.render(kRate / 4));
}

}  // namespace

TEST_CASE("the click is audible and louder on the side of the wand") {
  auto a = loopback();
  const Channels right = play_and_measure(*a, Cue::click, {1.0f, 0.0f, 0.0f});
  const Channels left = play_and_measure(*a, Cue::click, {-1.0f, 0.0f, 0.0f});
  CHECK(right.left + right.right > 1e-3);
  CHECK(right.right > 1.5 * right.left);
  CHECK(left.left > 1.5 * left.right);
  // Straight ahead: balanced.
  const Channels ahead = play_and_measure(*a, Cue::click, {0.0f, 0.0f, -1.0f});
  CHECK(ahead.left == doctest::Approx(ahead.right).epsilon(0.1));
}

TEST_CASE("the listener follows the head: turned around, +x is on the left") {
  auto a = loopback();
  Pose turned;
  turned.orientation = glm::angleAxis(3.14159265f, glm::vec3(0.0f, 1.0f, 0.0f));
  a->set_listener(turned);
  const Channels c = play_and_measure(*a, Cue::click, {1.0f, 0.0f, 0.0f});
  CHECK(c.left > 1.5 * c.right);
}

TEST_CASE("volume scales the cue and mute silences it") {
  auto a = loopback();
  const Channels full = play_and_measure(*a, Cue::tool_selected, {0.5f, 0.0f, -0.5f});
  a->set_volume(0.5f);
  const Channels half = play_and_measure(*a, Cue::tool_selected, {0.5f, 0.0f, -0.5f});
  CHECK(half.right == doctest::Approx(full.right * 0.5).epsilon(0.1));
  a->set_muted(true);
  const Channels muted = play_and_measure(*a, Cue::tool_selected, {0.5f, 0.0f, -0.5f});
  CHECK(muted.left + muted.right < 1e-6);
  a->set_volume(7.0f);
  CHECK(a->volume() == 1.0f);
}

TEST_CASE("the tool-selection sound is longer than the click") {
  const auto click = synthesize(Cue::click, kRate);
  const auto chime = synthesize(Cue::tool_selected, kRate);
  CHECK(click.size() == std::size_t(kRate / 50));
  CHECK(chime.size() > 5 * click.size());
  int peak = 0;
  for (std::int16_t s : click) peak = std::max(peak, std::abs(int(s)));
  CHECK(peak > 3000);   // audible
  CHECK(peak < 20000);  // subtle
}

TEST_CASE("a missing sound device leaves the cues silent with a reason, not a crash") {
  std::unique_ptr<Audio> a = Audio::open("no such device");
  REQUIRE(a != nullptr);
  CHECK_FALSE(a->has_device());
  CHECK(a->status() == "audio: no sound device 'no such device'; cues are silent");
  a->set_listener({});
  a->play(Cue::click, {1.0f, 0.0f, 0.0f});
  a->set_volume(0.3f);
  CHECK(a->render(64).empty());
}

}  // namespace imc::render
