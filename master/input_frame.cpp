// InputFrame assembly from tracking replies and a real joystick (see input_frame.h).
#include "master/input_frame.h"

namespace imc::master {
namespace {

Pose to_pose(const protocol::TrackedPose& p) {
  return Pose{p.position, p.rotation};
}

Buttons to_buttons(const protocol::JoystickButtons& b) {
  return Buttons{b.trigger, b.pull_out, b.cursor_up, b.push_in, b.cursor_down};
}

}  // namespace

InputFrame InputAssembler::from_tracking(const protocol::TrackingFrame& reply,
                                         std::uint64_t timestamp_us) {
  InputFrame f;
  f.timestamp_us = timestamp_us;
  if (reply.glasses) {
    glasses_ = to_pose(*reply.glasses);
    f.glasses_tracked = true;
  }
  if (reply.joystick) {
    joystick_pose_ = to_pose(*reply.joystick);
    f.joystick_tracked = true;
  }
  f.glasses = glasses_;
  f.joystick = joystick_pose_;
  if (joystick_) {
    f.buttons = joystick_->buttons;
  } else if (reply.buttons) {
    f.buttons = to_buttons(*reply.buttons);
  }
  return f;
}

void InputAssembler::set_joystick(const JoystickSample& sample) {
  joystick_ = sample;
}

}  // namespace imc::master
