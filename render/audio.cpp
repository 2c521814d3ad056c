#include "render/audio.h"

#include <algorithm>
#include <cmath>

#include <AL/al.h>
#include <AL/alc.h>
#include <AL/alext.h>

#if __has_include(<spdlog/spdlog.h>)
#include <spdlog/spdlog.h>
#define IMC_AUDIO_LOG(...) spdlog::warn(__VA_ARGS__)
#else
#define IMC_AUDIO_LOG(...) ((void)0)
#endif

namespace imc::render {

namespace {
constexpr int kSources = 8;
constexpr float kTwoPi = 6.2831853f;

ALCdevice* dev(void* p) {
  return static_cast<ALCdevice*>(p);
}
ALCcontext* ctx(void* p) {
  return static_cast<ALCcontext*>(p);
}
}  // namespace

std::vector<std::int16_t> synthesize(Cue cue, int rate) {
  std::vector<float> s;
  if (cue == Cue::click) {
    // 20 ms: a 2.2 kHz tick with a fast exponential decay and a little noise.
    const int n = rate / 50;
    std::uint32_t noise = 0x9E3779B9u;
    for (int i = 0; i < n; ++i) {
      const float t = float(i) / float(rate);
      noise = noise * 1664525u + 1013904223u;
      const float white = float(noise >> 8) / float(1u << 24) * 2.0f - 1.0f;
      const float env = std::exp(-t * 250.0f);
      s.push_back(env * (0.35f * std::sin(kTwoPi * 2200.0f * t) + 0.1f * white));
    }
  } else {
    // 200 ms: two rising tones (660 Hz then 990 Hz) with soft attack and release.
    const int n = rate / 5;
    for (int i = 0; i < n; ++i) {
      const float t = float(i) / float(rate);
      const float f = t < 0.08f ? 660.0f : 990.0f;
      const float local = t < 0.08f ? t : t - 0.08f;
      const float env = std::min(1.0f, local * 200.0f) * std::exp(-local * 18.0f);
      s.push_back(0.4f * env * std::sin(kTwoPi * f * t));
    }
  }
  std::vector<std::int16_t> out(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    out[i] = static_cast<std::int16_t>(std::lround(std::clamp(s[i], -1.0f, 1.0f) * 32767.0f));
  }
  return out;
}

std::unique_ptr<Audio> Audio::open(const std::string& device_name) {
  std::unique_ptr<Audio> a(new Audio());
  ALCdevice* d = alcOpenDevice(device_name.empty() ? nullptr : device_name.c_str());
  if (d == nullptr) {
    a->status_ = "audio: no sound device" +
                 (device_name.empty() ? std::string() : " '" + device_name + "'") +
                 "; cues are silent";
    IMC_AUDIO_LOG("{}", a->status_);
    return a;
  }
  a->device_ = d;
  if (!a->init_context(nullptr)) IMC_AUDIO_LOG("{}", a->status_);
  return a;
}

base::Result<std::unique_ptr<Audio>> Audio::open_loopback(int sample_rate) {
  const auto unavailable = [](std::string what) {
    return base::Error{base::ErrorKind::unsupported, "audio", {}, std::move(what)};
  };
  if (alcIsExtensionPresent(nullptr, "ALC_SOFT_loopback") != ALC_TRUE)
    return unavailable("ALC_SOFT_loopback is not available");
  auto open_fn = reinterpret_cast<LPALCLOOPBACKOPENDEVICESOFT>(
      alcGetProcAddress(nullptr, "alcLoopbackOpenDeviceSOFT"));
  auto supported = reinterpret_cast<LPALCISRENDERFORMATSUPPORTEDSOFT>(
      alcGetProcAddress(nullptr, "alcIsRenderFormatSupportedSOFT"));
  auto render_fn = alcGetProcAddress(nullptr, "alcRenderSamplesSOFT");
  if (open_fn == nullptr || supported == nullptr || render_fn == nullptr)
    return unavailable("loopback functions missing");
  ALCdevice* d = open_fn(nullptr);
  if (d == nullptr)
    return base::Error{base::ErrorKind::io, "audio", {}, "cannot open a loopback device"};
  std::unique_ptr<Audio> a(new Audio());
  a->device_ = d;
  a->loopback_ = true;
  a->sample_rate_ = sample_rate;
  a->render_fn_ = reinterpret_cast<void*>(render_fn);
  if (supported(d, sample_rate, ALC_STEREO_SOFT, ALC_FLOAT_SOFT) != ALC_TRUE) {
    return unavailable("loopback cannot render stereo float at " + std::to_string(sample_rate) +
                       " Hz");
  }
  const int attributes[] = {ALC_FORMAT_CHANNELS_SOFT,
                            ALC_STEREO_SOFT,
                            ALC_FORMAT_TYPE_SOFT,
                            ALC_FLOAT_SOFT,
                            ALC_FREQUENCY,
                            sample_rate,
                            ALC_HRTF_SOFT,
                            ALC_FALSE,
                            0};
  if (!a->init_context(attributes))
    return base::Error{base::ErrorKind::io, "audio", {}, "cannot create an OpenAL context"};
  return a;
}

bool Audio::init_context(const int* attributes) {
  ALCcontext* c = alcCreateContext(dev(device_), attributes);
  if (c == nullptr || alcMakeContextCurrent(c) != ALC_TRUE) {
    if (c != nullptr) alcDestroyContext(c);
    status_ = "audio: cannot create an OpenAL context; cues are silent";
    return false;
  }
  context_ = c;
  if (!loopback_) {
    ALCint rate = 0;
    alcGetIntegerv(dev(device_), ALC_FREQUENCY, 1, &rate);
    if (rate > 0) sample_rate_ = rate;
  }
  alGenBuffers(2, buffers_);
  for (Cue cue : {Cue::click, Cue::tool_selected}) {
    const std::vector<std::int16_t> pcm = synthesize(cue, sample_rate_);
    alBufferData(buffers_[cue == Cue::click ? 0 : 1], AL_FORMAT_MONO16, pcm.data(),
                 static_cast<ALsizei>(pcm.size() * sizeof(std::int16_t)), sample_rate_);
  }
  sources_.resize(kSources);
  alGenSources(kSources, sources_.data());
  for (unsigned s : sources_) {
    alSourcef(s, AL_REFERENCE_DISTANCE, 1.0f);
    alSourcef(s, AL_ROLLOFF_FACTOR, 1.0f);
  }
  const char* name = alcGetString(dev(device_), ALC_DEVICE_SPECIFIER);
  status_ = std::string("audio: ") +
            (loopback_ ? "loopback" : "device '" + std::string(name ? name : "?") + "'") + " at " +
            std::to_string(sample_rate_) + " Hz";
  apply_gain();
  return alGetError() == AL_NO_ERROR;
}

Audio::~Audio() {
  if (context_ != nullptr) {
    alcMakeContextCurrent(ctx(context_));
    alDeleteSources(static_cast<ALsizei>(sources_.size()), sources_.data());
    alDeleteBuffers(2, buffers_);
    alcMakeContextCurrent(nullptr);
    alcDestroyContext(ctx(context_));
  }
  if (device_ != nullptr) alcCloseDevice(dev(device_));
}

void Audio::apply_gain() {
  if (context_ == nullptr) return;
  alcMakeContextCurrent(ctx(context_));
  alListenerf(AL_GAIN, muted_ ? 0.0f : volume_);
}

void Audio::set_volume(float volume) {
  volume_ = std::clamp(volume, 0.0f, 1.0f);
  apply_gain();
}

void Audio::set_muted(bool muted) {
  muted_ = muted;
  apply_gain();
}

void Audio::set_listener(const Pose& head) {
  if (context_ == nullptr) return;
  alcMakeContextCurrent(ctx(context_));
  const glm::vec3 at = head.orientation * glm::vec3(0.0f, 0.0f, -1.0f);
  const glm::vec3 up = head.orientation * glm::vec3(0.0f, 1.0f, 0.0f);
  const float orientation[6] = {at.x, at.y, at.z, up.x, up.y, up.z};
  alListener3f(AL_POSITION, head.position.x, head.position.y, head.position.z);
  alListenerfv(AL_ORIENTATION, orientation);
}

void Audio::play(Cue cue, glm::vec3 position) {
  if (context_ == nullptr || sources_.empty()) return;
  alcMakeContextCurrent(ctx(context_));
  const unsigned s = sources_[next_source_];
  next_source_ = (next_source_ + 1) % sources_.size();
  alSourceStop(s);
  alSourcei(s, AL_BUFFER, static_cast<ALint>(buffers_[cue == Cue::click ? 0 : 1]));
  alSource3f(s, AL_POSITION, position.x, position.y, position.z);
  alSourcePlay(s);
}

std::vector<float> Audio::render(int frames) {
  if (!loopback_ || context_ == nullptr || frames <= 0) return {};
  alcMakeContextCurrent(ctx(context_));
  std::vector<float> out(static_cast<std::size_t>(frames) * 2);
  reinterpret_cast<LPALCRENDERSAMPLESSOFT>(render_fn_)(dev(device_), out.data(), frames);
  return out;
}

}  // namespace imc::render
