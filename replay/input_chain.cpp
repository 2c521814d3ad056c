#include "replay/input_chain.h"

#include <bit>

#include <xxhash.h>

#include "protocol/bytes.h"
#include "protocol/tracking.h"

namespace imc::replay {

namespace {

void put_pose(protocol::Bytes& b, const std::optional<protocol::TrackedPose>& p) {
  b.push_back(p ? 1 : 0);
  if (!p) return;
  for (double v : p->position) protocol::put_u64(b, std::bit_cast<std::uint64_t>(v));
  for (double v : p->rotation) protocol::put_u64(b, std::bit_cast<std::uint64_t>(v));
}

}  // namespace

std::vector<InputLink> input_chain(const record::Capture& capture) {
  std::vector<InputLink> chain;
  chain.reserve(capture.events.size());
  std::uint64_t h = 0;
  protocol::Bytes b;
  for (std::size_t i = 0; i < capture.events.size(); ++i) {
    const record::InputEvent& e = capture.events[i];
    InputLink link{i, e.time_us, 0, false};
    b.clear();
    protocol::put_u64(b, e.time_us);
    b.push_back(static_cast<std::uint8_t>(e.kind));
    if (e.kind == record::EventKind::tracking_reply) {
      const auto parsed = protocol::parse_reply(e.reply);
      if (!parsed.ok()) {
        link.malformed = true;
        protocol::put_u64(b, parsed.error().where().offset().value_or(0));
      } else {
        const protocol::TrackingFrame& f = parsed.value();
        put_pose(b, f.glasses);
        put_pose(b, f.joystick);
        b.push_back(f.buttons ? 1 : 0);
        if (f.buttons) {
          protocol::put_u64(b, std::bit_cast<std::uint64_t>(f.buttons->trigger));
          b.push_back(static_cast<std::uint8_t>(f.buttons->pull_out | f.buttons->cursor_up << 1 |
                                                f.buttons->push_in << 2 |
                                                f.buttons->cursor_down << 3));
        }
      }
    } else if (e.kind == record::EventKind::joystick) {
      b.push_back(e.joystick.device);
      b.push_back(e.joystick.button);
      protocol::put_u32(b, std::bit_cast<std::uint32_t>(e.joystick.value));
    } else if (e.kind == record::EventKind::operator_tool) {
      protocol::put_u32(b, e.tool);
    } else if (e.kind == record::EventKind::operator_command ||
               e.kind == record::EventKind::library_mesh) {
      protocol::encode_into(e.command, b);
    }
    h = XXH3_64bits_withSeed(b.data(), b.size(), h);
    link.hash = h;
    chain.push_back(link);
  }
  return chain;
}

}  // namespace imc::replay
