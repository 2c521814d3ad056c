// Object frames and grabs (see object_frame.h).
#include "master/object_frame.h"

#include <cmath>

namespace imc::master {

DQuat quat_mul(const DQuat& a, const DQuat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

DQuat quat_conj(const DQuat& q) {
  return {q[0], -q[1], -q[2], -q[3]};
}

DVec3 quat_rotate(const DQuat& q, const DVec3& v) {
  const DQuat p = quat_mul(quat_mul(q, DQuat{0.0, v[0], v[1], v[2]}), quat_conj(q));
  return {p[1], p[2], p[3]};
}

namespace {
DQuat normalised(const DQuat& q) {
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!(n2 > 0.0)) return {1.0, 0.0, 0.0, 0.0};
  const double n = std::sqrt(n2);  // correctly rounded everywhere (DESIGN.md §4)
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}
}  // namespace

ObjectFrame ObjectFrame::of(const protocol::Transform& t) {
  return ObjectFrame{{t.position[0], t.position[1], t.position[2]},
                     {t.rotation[0], t.rotation[1], t.rotation[2], t.rotation[3]},
                     t.scale};
}

protocol::Transform ObjectFrame::transform() const {
  const DQuat q = normalised(rotation);
  return protocol::Transform{{static_cast<float>(position[0]), static_cast<float>(position[1]),
                              static_cast<float>(position[2])},
                             {static_cast<float>(q[0]), static_cast<float>(q[1]),
                              static_cast<float>(q[2]), static_cast<float>(q[3])},
                             static_cast<float>(scale)};
}

bool ObjectFrame::is_identity() const {
  return position == DVec3{0.0, 0.0, 0.0} && rotation == DQuat{1.0, 0.0, 0.0, 0.0} && scale == 1.0;
}

DVec3 ObjectFrame::to_local(const DVec3& w) const {
  if (is_identity()) return w;  // bit for bit what the room frame gives (old sessions)
  const DVec3 r = quat_rotate(quat_conj(rotation),
                              DVec3{w[0] - position[0], w[1] - position[1], w[2] - position[2]});
  return {r[0] / scale, r[1] / scale, r[2] / scale};
}

DVec3 ObjectFrame::direction_to_local(const DVec3& d) const {
  if (rotation == DQuat{1.0, 0.0, 0.0, 0.0}) return d;
  return quat_rotate(quat_conj(rotation), d);
}

DQuat ObjectFrame::rotation_to_local(const DQuat& q) const {
  if (rotation == DQuat{1.0, 0.0, 0.0, 0.0}) return q;
  return quat_mul(quat_conj(rotation), q);
}

DVec3 ObjectFrame::to_world(const DVec3& l) const {
  if (is_identity()) return l;
  const DVec3 r = quat_rotate(rotation, DVec3{l[0] * scale, l[1] * scale, l[2] * scale});
  return {r[0] + position[0], r[1] + position[1], r[2] + position[2]};
}

InputFrame ObjectFrame::to_local(const InputFrame& f) const {
  if (is_identity()) return f;
  InputFrame l = f;
  l.glasses.position = to_local(f.glasses.position);
  l.glasses.rotation = rotation_to_local(f.glasses.rotation);
  l.joystick.position = to_local(f.joystick.position);
  l.joystick.rotation = rotation_to_local(f.joystick.rotation);
  return l;
}

ObjectFrame grabbed(const ObjectFrame& object_start, const Pose& wand_start, const Pose& wand_now) {
  const DQuat delta = normalised(quat_mul(wand_now.rotation, quat_conj(wand_start.rotation)));
  const DVec3& s = wand_start.position;
  const DVec3 offset =
      quat_rotate(delta, DVec3{object_start.position[0] - s[0], object_start.position[1] - s[1],
                               object_start.position[2] - s[2]});
  ObjectFrame out = object_start;
  out.rotation = normalised(quat_mul(delta, object_start.rotation));
  out.position = {wand_now.position[0] + offset[0], wand_now.position[1] + offset[1],
                  wand_now.position[2] + offset[2]};
  return out;
}

}  // namespace imc::master
