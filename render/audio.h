// 3D audio cues through OpenAL Soft: a subtle click on each action and a chime on tool
// selection, played at the wand's position so the direction is heard, with volume and
// mute. Without a sound device it stays silent and says why (status(), one log line)
// instead of failing. The loopback variant renders into memory for tests.
// Owns its device, context, buffers and sources; use from one thread. Not replicated.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "base/error.h"
#include "render/view_state.h"

namespace imc::render {

enum class Cue { click, tool_selected };

// The cue's waveform: mono, 16-bit, at `sample_rate`. Deterministic; exposed for tests.
std::vector<std::int16_t> synthesize(Cue cue, int sample_rate);

class Audio {
 public:
  // Opens `device_name` (empty: the default device). Never fails: without a device
  // the object is silent, has_device() is false and status() names the reason.
  static std::unique_ptr<Audio> open(const std::string& device_name = {});
  // An OpenAL Soft loopback device rendering stereo float at `sample_rate` into
  // render(); an error when ALC_SOFT_loopback is missing ("audio: ALC_SOFT_loopback is
  // not available") or cannot render that format.
  static base::Result<std::unique_ptr<Audio>> open_loopback(int sample_rate);

  ~Audio();
  Audio(const Audio&) = delete;
  Audio& operator=(const Audio&) = delete;

  bool has_device() const { return context_ != nullptr; }
  const std::string& status() const { return status_; }

  void set_listener(const Pose& head);
  void set_volume(float volume);  // clamped to [0, 1]
  void set_muted(bool muted);
  float volume() const { return volume_; }
  bool muted() const { return muted_; }

  // Starts the cue at `position` (room coordinates). No-op without a device.
  void play(Cue cue, glm::vec3 position);

  // Loopback only: the next `frames` stereo frames, interleaved L R (empty otherwise).
  std::vector<float> render(int frames);

 private:
  Audio() = default;
  bool init_context(const int* attributes);
  void apply_gain();

  void* device_ = nullptr;   // ALCdevice*
  void* context_ = nullptr;  // ALCcontext*
  bool loopback_ = false;
  int sample_rate_ = 44100;
  unsigned buffers_[2] = {0, 0};
  std::vector<unsigned> sources_;
  std::size_t next_source_ = 0;
  float volume_ = 0.8f;
  bool muted_ = false;
  std::string status_;
  void* render_fn_ = nullptr;  // LPALCRENDERSAMPLESSOFT
};

}  // namespace imc::render
