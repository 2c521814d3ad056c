// DTrack's room and devices onto IMC's tracking frame (docs/dtrack.md): the configured
// room transform (DTrack's frame and millimetres -> IMC's room frame and metres), which
// body is the head, which Flystick the wand, and which of its buttons (or joystick
// axis) are IMC's trigger, pull out, push in, cursor up and down. dtrack_to_tracking
// makes the protocol::TrackingFrame that the thesis protocol's parser makes, so the
// master's input path stays one; tracking_to_dtrack is its inverse for imc-tracksim.
// Pure functions, deterministic (only + - * / sqrt and base/det_math.h). Not on the
// replicated path.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "protocol/dtrack.h"
#include "protocol/tracking.h"

namespace imc::protocol {

// Flystick button indices (bit numbers of the 6df2 button words, 0-based); -1: none.
// The defaults are DESIGN.md §6's joystick order on a Flystick's buttons 0-4.
struct DtrackButtonMap {
  int trigger = 0;
  int pull_out = 1;
  int cursor_up = 2;
  int push_in = 3;
  int cursor_down = 4;
  // IMC's undo and redo (the shelf's undo and redo tools, docs/dtrack.md); none by
  // default. Not among the thesis protocol's buttons: the master makes a tool use of
  // each press (master/dtrack_input.h).
  int undo = -1;
  int redo = -1;
  bool operator==(const DtrackButtonMap&) const = default;
};

struct DtrackMapping {
  // room_m = rotation * (dtrack_mm / 1000) + translation_m; rotation row by row (row i:
  // IMC's axis i in DTrack's frame). A rotation: orthonormal, determinant +1.
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> translation_m{0.0, 0.0, 0.0};  // DTrack's origin in the room
  std::uint32_t head_body = 0;                         // the 6d body worn as the glasses
  std::uint32_t wand_flystick = 0;                     // the 6df2 Flystick used as the wand
  DtrackButtonMap buttons;
  // A joystick axis as cursor up (> 0.5) and down (< -0.5), besides the buttons; -1: none.
  int cursor_axis = -1;
  bool operator==(const DtrackMapping&) const = default;
};

// Whether a matrix (row by row) is a rotation: rows orthonormal and determinant +1,
// each within `tolerance`.
[[nodiscard]] bool is_rotation_matrix(const std::array<double, 9>& rows, double tolerance);

// A DTrack pose (millimetres, column-wise matrix) in the room (metres, unit quaternion w
// first, w >= 0). nullopt when the matrix is not a rotation within 1e-3 (garbled data).
[[nodiscard]] std::optional<TrackedPose> dtrack_pose_to_room(const DtrackMapping& mapping,
                                                             const DtrackVec3& position_mm,
                                                             const DtrackRotation& rotation);
// The inverse, for imc-tracksim: the room pose as DTrack would send it.
void room_pose_to_dtrack(const DtrackMapping& mapping, const TrackedPose& pose,
                         DtrackVec3& position_mm, DtrackRotation& rotation);
// The Euler angles DTrack sends beside a matrix: eta theta phi in degrees with
// R = Rx(eta) Ry(theta) Rz(phi).
[[nodiscard]] DtrackVec3 dtrack_angles_deg(const DtrackRotation& rotation);

// The mapped buttons of a Flystick (trigger 1.0 when pressed, 0.0 when not).
[[nodiscard]] JoystickButtons dtrack_buttons(const DtrackMapping& mapping, const DtrackFlystick& f);
// Whether the Flystick holds its undo / redo button down (false where none is mapped).
struct DtrackEditButtons {
  bool undo = false;
  bool redo = false;
  bool operator==(const DtrackEditButtons&) const = default;
};
[[nodiscard]] DtrackEditButtons dtrack_edit_buttons(const DtrackMapping& mapping,
                                                    const DtrackFlystick& f);

// Why a datagram's targets were left out of its tracking frame (counted by the input).
struct DtrackMapNotes {
  bool head_untracked = false;  // the head body absent or quality < 0
  bool wand_untracked = false;  // the wand Flystick absent or quality < 0
  bool bad_rotation = false;    // a head or wand matrix that is not a rotation
};

// The tracking frame of one DTrack frame: glasses = the head body when tracked
// (quality >= 0), joystick = the wand Flystick's pose when tracked, buttons = the wand
// Flystick's buttons whenever it is in the frame (also untracked: its radio still
// works). No id, no other targets or markers. An absent target is held by the master
// (InputAssembler) at its last pose, as with the thesis protocol.
[[nodiscard]] TrackingFrame dtrack_to_tracking(const DtrackMapping& mapping, const DtrackFrame& f,
                                               DtrackMapNotes* notes = nullptr);

// What a DTrack system would send for `frame` (imc-tracksim --dtrack): fr, ts, 6dcal,
// the Flysticks 0..wand (the wand with the frame's joystick pose, quality -1 with a zero
// pose when the frame has none, and its buttons; the others untracked) and the bodies
// 0..head (the head from the glasses, quality -1 when absent; the others untracked).
[[nodiscard]] DtrackFrame tracking_to_dtrack(const DtrackMapping& mapping,
                                             const TrackingFrame& frame,
                                             std::uint32_t frame_counter, double timestamp_s);

}  // namespace imc::protocol
