// Scene mode on the master (docs/architecture.md §5 "Scene objects"): the room frame
// to an object's own frame and back (world = position + rotation * (scale * local)),
// and the grab that moves an object rigidly with the wand. Products, sums, one division
// by the scale and correctly rounded sqrt only (DESIGN.md §4), in double like the rest
// of the master's input logic; the results travel in commands as floats.
#pragma once

#include "master/input_frame.h"
#include "protocol/command.h"

namespace imc::master {

struct ObjectFrame {
  DVec3 position{0.0, 0.0, 0.0};
  DQuat rotation{1.0, 0.0, 0.0, 0.0};
  double scale = 1.0;

  static ObjectFrame of(const protocol::Transform& t);
  [[nodiscard]] protocol::Transform transform() const;  // rotation normalised
  [[nodiscard]] bool is_identity() const;

  [[nodiscard]] DVec3 to_local(const DVec3& world) const;
  [[nodiscard]] DVec3 direction_to_local(const DVec3& world) const;  // no scale: stays unit
  [[nodiscard]] DQuat rotation_to_local(const DQuat& world) const;
  [[nodiscard]] DVec3 to_world(const DVec3& local) const;
  // The glasses and the wand of `frame` as seen from this frame.
  [[nodiscard]] InputFrame to_local(const InputFrame& frame) const;
};

DQuat quat_mul(const DQuat& a, const DQuat& b);
DQuat quat_conj(const DQuat& q);
DVec3 quat_rotate(const DQuat& q, const DVec3& v);

// A grab: the object follows the wand as if held, from where both were when it began.
// The new frame is wand_now * inverse(wand_start) * object_start.
[[nodiscard]] ObjectFrame grabbed(const ObjectFrame& object_start, const Pose& wand_start,
                                  const Pose& wand_now);

}  // namespace imc::master
