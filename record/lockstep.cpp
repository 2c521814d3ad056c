#include "record/lockstep.h"

#include "record/file_io.h"

#include <algorithm>
#include <cmath>

namespace imc::record {

std::uint64_t capture_period_us(const CaptureInfo& info) {
  if (info.tracking_rate_hz == 0) return 0;
  const double rate = std::clamp(static_cast<double>(info.tracking_rate_hz), 1.0, 1000.0);
  return static_cast<std::uint64_t>(std::llround(1e6 / rate));  // as master/net/tracking_client.cpp
}

base::Result<std::vector<LockstepReply>> lockstep_replies(const Capture& capture) {
  const std::uint64_t period = capture_period_us(capture.info);
  if (period == 0) {
    return base::Error{base::ErrorKind::bad_value, "capture", {}, "tracking_rate_hz", "> 0", "0"};
  }
  std::vector<LockstepReply> out;
  protocol::JoystickButtons joystick;  // a real joystick's state (MasterReplay::feed_input)
  bool has_joystick = false;
  for (std::size_t i = 0; i < capture.events.size(); ++i) {
    const InputEvent& e = capture.events[i];
    if (e.kind == EventKind::joystick) {
      const bool pressed = e.joystick.value >= 0.5f;
      switch (e.joystick.button) {
        case 1:
          joystick.trigger = e.joystick.value;
          break;
        case 2:
          joystick.pull_out = pressed;
          break;
        case 3:
          joystick.cursor_up = pressed;
          break;
        case 4:
          joystick.push_in = pressed;
          break;
        case 5:
          joystick.cursor_down = pressed;
          break;
        default:
          continue;
      }
      has_joystick = true;
      continue;
    }
    if (e.kind != EventKind::tracking_reply) continue;
    auto parsed = protocol::parse_reply(e.reply);
    if (!parsed.ok()) continue;  // MasterReplay drops it too (counted as malformed)
    if (e.time_us % period != 0) {
      return base::Error{base::ErrorKind::bad_value,
                         "capture event " + std::to_string(i),
                         {},
                         "time_us",
                         "a multiple of the tracking period " + std::to_string(period) + " us",
                         std::to_string(e.time_us)};
    }
    const std::uint64_t tick = e.time_us / period;
    if (tick > 0xFFFFFFFFu) {
      return base::Error{base::ErrorKind::over_limit,
                         "capture event " + std::to_string(i),
                         {},
                         "tick",
                         "<= 4294967295",
                         std::to_string(tick)};
    }
    if (!out.empty() && tick <= out.back().tick) {
      return base::Error{base::ErrorKind::bad_value,
                         "capture event " + std::to_string(i),
                         {},
                         "tick",
                         "after the previous reply's tick " + std::to_string(out.back().tick),
                         std::to_string(tick)};
    }
    LockstepReply r;
    r.tick = tick;
    r.frame = std::move(parsed.value());
    r.frame.id = static_cast<std::uint32_t>(tick);
    if (has_joystick) r.frame.buttons = joystick;
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<LockstepOperator> lockstep_operators(const Capture& capture) {
  std::vector<LockstepOperator> out;
  std::uint64_t frames = 0;  // the replies lockstep_replies() serves: every well-formed one
  for (const InputEvent& e : capture.events) {
    if (e.kind == EventKind::tracking_reply) {
      frames += protocol::parse_reply(e.reply).ok() ? 1 : 0;
    } else if (is_operator_event(e) || e.kind == EventKind::library_mesh) {
      out.push_back({frames, e});  // library_mesh: the load slots the live master had
    }
  }
  return out;
}

base::Result<OperatorInput> read_operator_input(const std::string& path) {
  auto bytes = read_file(path);
  if (!bytes) return std::move(bytes).error();
  CaptureRead r = read_capture(bytes.value());
  if (!r.has_header) {
    if (r.error) return std::move(*r.error).within(path);
    return base::Error{base::ErrorKind::truncated_header, path, {}, "no capture header"};
  }
  OperatorInput out;
  out.await_button = r.capture.info.await_button;
  out.info = r.capture.info;
  out.events = lockstep_operators(r.capture);
  if (r.error) out.damage = std::move(*r.error).within(path);
  return out;
}

const LockstepReply* lockstep_reply_at_or_after(const std::vector<LockstepReply>& replies,
                                                std::uint64_t tick) {
  const auto it =
      std::lower_bound(replies.begin(), replies.end(), tick,
                       [](const LockstepReply& r, std::uint64_t t) { return r.tick < t; });
  return it == replies.end() ? nullptr : &*it;
}

}  // namespace imc::record
