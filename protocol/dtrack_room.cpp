#include "protocol/dtrack_room.h"

#include <algorithm>
#include <cmath>

#include "base/det_math.h"

namespace imc::protocol {
namespace {

using Mat = std::array<double, 9>;  // row by row

// DTrack's column-wise b0..b8 as rows.
Mat rows_of(const DtrackRotation& b) {
  return {b[0], b[3], b[6], b[1], b[4], b[7], b[2], b[5], b[8]};
}
DtrackRotation columns_of(const Mat& m) {
  return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]};
}

Mat multiply(const Mat& a, const Mat& b) {
  Mat r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
  return r;
}

Mat transpose(const Mat& m) {
  return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]};
}

DtrackVec3 apply(const Mat& m, const DtrackVec3& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

// Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (Shepperd's method: the
// largest of the four squares first, so no cancellation).
std::array<double, 4> quaternion_of(const Mat& m) {
  const double trace = m[0] + m[4] + m[8];
  double w = 0, x = 0, y = 0, z = 0;
  if (trace > 0.0) {
    const double s = base::det::sqrt(trace + 1.0) * 2.0;
    w = s / 4.0;
    x = (m[7] - m[5]) / s;
    y = (m[2] - m[6]) / s;
    z = (m[3] - m[1]) / s;
  } else if (m[0] > m[4] && m[0] > m[8]) {
    const double s = base::det::sqrt(1.0 + m[0] - m[4] - m[8]) * 2.0;
    w = (m[7] - m[5]) / s;
    x = s / 4.0;
    y = (m[1] + m[3]) / s;
    z = (m[2] + m[6]) / s;
  } else if (m[4] > m[8]) {
    const double s = base::det::sqrt(1.0 + m[4] - m[0] - m[8]) * 2.0;
    w = (m[2] - m[6]) / s;
    x = (m[1] + m[3]) / s;
    y = s / 4.0;
    z = (m[5] + m[7]) / s;
  } else {
    const double s = base::det::sqrt(1.0 + m[8] - m[0] - m[4]) * 2.0;
    w = (m[3] - m[1]) / s;
    x = (m[2] + m[6]) / s;
    y = (m[5] + m[7]) / s;
    z = s / 4.0;
  }
  const double n = base::det::sqrt(w * w + x * x + y * y + z * z);
  const double sign = w < 0.0 ? -1.0 : 1.0;
  return {sign * w / n, sign * x / n, sign * y / n, sign * z / n};
}

Mat matrix_of(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z),       2.0 * (x * z + w * y),
          2.0 * (x * y + w * z),       1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
          2.0 * (x * z - w * y),       2.0 * (y * z + w * x),       1.0 - 2.0 * (x * x + y * y)};
}

bool pressed(const DtrackFlystick& f, int index) {
  return index >= 0 && f.button(static_cast<std::uint32_t>(index));
}

void set_button(DtrackFlystick& f, int index, bool on) {
  if (index < 0 || !on) return;
  const auto i = static_cast<std::uint32_t>(index);
  f.button_words[i / 32] |= 1u << (i % 32);
}

}  // namespace

bool is_rotation_matrix(const std::array<double, 9>& r, double tolerance) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double dot =
          r[i * 3] * r[j * 3] + r[i * 3 + 1] * r[j * 3 + 1] + r[i * 3 + 2] * r[j * 3 + 2];
      const double want = i == j ? 1.0 : 0.0;
      if (!(std::fabs(dot - want) <= tolerance)) return false;  // also NaN
    }
  }
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  return std::fabs(det - 1.0) <= tolerance;
}

std::optional<TrackedPose> dtrack_pose_to_room(const DtrackMapping& mapping,
                                               const DtrackVec3& position_mm,
                                               const DtrackRotation& rotation) {
  const Mat body = rows_of(rotation);
  if (!is_rotation_matrix(body, 1e-3)) return std::nullopt;
  const DtrackVec3 metres{position_mm[0] / 1000.0, position_mm[1] / 1000.0,
                          position_mm[2] / 1000.0};
  const DtrackVec3 p = apply(mapping.rotation, metres);
  TrackedPose pose;
  pose.position = {p[0] + mapping.translation_m[0], p[1] + mapping.translation_m[1],
                   p[2] + mapping.translation_m[2]};
  pose.rotation = quaternion_of(multiply(mapping.rotation, body));
  return pose;
}

void room_pose_to_dtrack(const DtrackMapping& mapping, const TrackedPose& pose,
                         DtrackVec3& position_mm, DtrackRotation& rotation) {
  const Mat inverse = transpose(mapping.rotation);
  const DtrackVec3 shifted{pose.position[0] - mapping.translation_m[0],
                           pose.position[1] - mapping.translation_m[1],
                           pose.position[2] - mapping.translation_m[2]};
  const DtrackVec3 p = apply(inverse, shifted);
  position_mm = {p[0] * 1000.0, p[1] * 1000.0, p[2] * 1000.0};
  rotation = columns_of(multiply(inverse, matrix_of(pose.rotation)));
}

DtrackVec3 dtrack_angles_deg(const DtrackRotation& b) {
  // Rows: R02 = b6 = sin(theta), R12 = b7, R22 = b8, R01 = b3, R00 = b0.
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const double s = std::clamp(b[6], -1.0, 1.0);
  return {base::det::atan2(-b[7], b[8]) * kDeg, base::det::asin(s) * kDeg,
          base::det::atan2(-b[3], b[0]) * kDeg};
}

JoystickButtons dtrack_buttons(const DtrackMapping& mapping, const DtrackFlystick& f) {
  const DtrackButtonMap& m = mapping.buttons;
  JoystickButtons b;
  b.trigger = pressed(f, m.trigger) ? 1.0 : 0.0;
  b.pull_out = pressed(f, m.pull_out);
  b.cursor_up = pressed(f, m.cursor_up);
  b.push_in = pressed(f, m.push_in);
  b.cursor_down = pressed(f, m.cursor_down);
  if (mapping.cursor_axis >= 0 &&
      static_cast<std::size_t>(mapping.cursor_axis) < f.joystick.size()) {
    const double v = f.joystick[static_cast<std::size_t>(mapping.cursor_axis)];
    b.cursor_up = b.cursor_up || v > 0.5;
    b.cursor_down = b.cursor_down || v < -0.5;
  }
  return b;
}

DtrackEditButtons dtrack_edit_buttons(const DtrackMapping& mapping, const DtrackFlystick& f) {
  return {.undo = pressed(f, mapping.buttons.undo), .redo = pressed(f, mapping.buttons.redo)};
}

TrackingFrame dtrack_to_tracking(const DtrackMapping& mapping, const DtrackFrame& f,
                                 DtrackMapNotes* notes) {
  DtrackMapNotes n;
  TrackingFrame out;
  if (const DtrackBody* head = f.find_body(mapping.head_body); head && head->quality >= 0.0) {
    out.glasses = dtrack_pose_to_room(mapping, head->position_mm, head->rotation);
    n.bad_rotation = !out.glasses;
  }
  n.head_untracked = !out.glasses;
  if (const DtrackFlystick* wand = f.find_flystick(mapping.wand_flystick)) {
    if (wand->quality >= 0.0) {
      out.joystick = dtrack_pose_to_room(mapping, wand->position_mm, wand->rotation);
      n.bad_rotation = n.bad_rotation || !out.joystick;
    }
    out.buttons = dtrack_buttons(mapping, *wand);
  }
  n.wand_untracked = !out.joystick;
  if (notes) *notes = n;
  return out;
}

DtrackFrame tracking_to_dtrack(const DtrackMapping& mapping, const TrackingFrame& frame,
                               std::uint32_t frame_counter, double timestamp_s) {
  const DtrackButtonMap& m = mapping.buttons;
  const int top_button =
      std::max({5, m.trigger, m.pull_out, m.cursor_up, m.push_in, m.cursor_down});
  const auto buttons = static_cast<std::uint32_t>(top_button + 1);
  const std::size_t axes = static_cast<std::size_t>(std::max(2, mapping.cursor_axis + 1));
  DtrackFrame d;
  d.frame_counter = frame_counter;
  d.timestamp_s = timestamp_s;
  d.calibrated_bodies = mapping.head_body + 1 + mapping.wand_flystick + 1;
  d.flysticks.emplace();
  d.flysticks->calibrated = mapping.wand_flystick + 1;
  for (std::uint32_t id = 0; id <= mapping.wand_flystick; ++id) {
    DtrackFlystick s;
    s.id = id;
    s.quality = -1.0;
    s.button_count = buttons;
    s.button_words.assign((buttons + 31) / 32, 0u);
    s.rotation.fill(0.0);  // DTrack sends zeros for an untracked pose
    s.joystick.assign(axes, 0.0);
    if (id == mapping.wand_flystick) {
      if (frame.joystick) {
        s.quality = 1.0;
        room_pose_to_dtrack(mapping, *frame.joystick, s.position_mm, s.rotation);
      }
      const JoystickButtons b = frame.buttons.value_or(JoystickButtons{});
      set_button(s, m.trigger, b.trigger >= 0.5);
      set_button(s, m.pull_out, b.pull_out);
      set_button(s, m.cursor_up, b.cursor_up);
      set_button(s, m.push_in, b.push_in);
      set_button(s, m.cursor_down, b.cursor_down);
      if (mapping.cursor_axis >= 0) {
        s.joystick[static_cast<std::size_t>(mapping.cursor_axis)] =
            b.cursor_up ? 1.0 : (b.cursor_down ? -1.0 : 0.0);
      }
    }
    d.flysticks->sticks.push_back(std::move(s));
  }
  DtrackBody head;
  head.id = mapping.head_body;
  if (frame.glasses) {
    head.quality = 1.0;
    room_pose_to_dtrack(mapping, *frame.glasses, head.position_mm, head.rotation);
    head.angles_deg = dtrack_angles_deg(head.rotation);
  } else {
    head.quality = -1.0;
    head.rotation.fill(0.0);
    head.angles_deg = DtrackVec3{0.0, 0.0, 0.0};
  }
  d.bodies = std::vector<DtrackBody>{head};
  return d;
}

}  // namespace imc::protocol
