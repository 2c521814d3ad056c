// DTrack datagrams -> the master's tracking input (see dtrack_input.h).
#include "master/dtrack_input.h"

#include <algorithm>
#include <cmath>

namespace imc::master {

const char* verdict_name(DtrackVerdict v) {
  switch (v) {
    case DtrackVerdict::accepted:
      return "accepted";
    case DtrackVerdict::refused:
      return "refused";
    case DtrackVerdict::no_frame_counter:
      return "no frame counter";
    case DtrackVerdict::duplicate:
      return "duplicate";
    case DtrackVerdict::late:
      return "late";
  }
  return "unknown";
}

DtrackInput::DtrackInput(DtrackInputOptions options) : options_(options) {
  const double rate = std::clamp(static_cast<double>(options_.frame_rate_hz), 1.0, 1000.0);
  period_us_ = static_cast<std::uint64_t>(std::llround(1e6 / rate));
  restart_frames_ = options_.restart_frames != 0
                        ? options_.restart_frames
                        : static_cast<std::uint32_t>(std::llround(2.0 * rate));
}

DtrackFeed DtrackInput::feed(std::string_view datagram) {
  ++stats_.datagrams;
  DtrackFeed out;
  auto parsed = protocol::parse_dtrack(datagram, options_.limits);
  if (!parsed.ok()) {
    ++stats_.refused;
    out.verdict = DtrackVerdict::refused;
    out.problems.push_back(std::move(parsed).error());
    return out;
  }
  protocol::DtrackDatagram d = std::move(parsed).value();
  stats_.malformed_lines += d.skipped_lines.size();
  out.problems = std::move(d.skipped_lines);
  if (!d.frame.frame_counter) {
    ++stats_.no_frame_counter;
    out.verdict = DtrackVerdict::no_frame_counter;
    return out;
  }
  const std::uint32_t raw = *d.frame.frame_counter;
  out.frame_counter = raw;
  // Serial number arithmetic (RFC 1982): the counter wraps at 2^32.
  const auto delta = static_cast<std::int32_t>(raw - last_raw_);
  const std::uint64_t distance = delta < 0
                                     ? static_cast<std::uint64_t>(-static_cast<std::int64_t>(delta))
                                     : static_cast<std::uint64_t>(delta);
  std::uint64_t unwrapped = raw;
  bool restart = false;
  if (started_ && delta == 0) {
    ++stats_.duplicates;
    out.verdict = DtrackVerdict::duplicate;
    return out;
  }
  if (started_ && delta < 0 && distance < restart_frames_) {
    ++stats_.late;
    out.verdict = DtrackVerdict::late;
    return out;
  }
  if (started_ && (delta < 0 || distance > 300ull * restart_frames_)) {
    // Far behind (DTrack restarted) or implausibly far ahead: a restart once a second
    // frame follows on from this one; until then a stray datagram, dropped as late.
    const bool follows = restart_candidate_ && raw != *restart_candidate_ &&
                         raw - *restart_candidate_ < restart_frames_;
    if (!follows) {
      restart_candidate_ = raw;
      ++stats_.late;
      out.verdict = DtrackVerdict::late;
      return out;
    }
    restart = true;
    unwrapped = last_ + 1;
  } else if (started_) {
    unwrapped = last_ + static_cast<std::uint64_t>(delta);
  }

  protocol::DtrackMapNotes notes;
  DtrackInputFrame in;
  in.frame = protocol::dtrack_to_tracking(options_.mapping, d.frame, &notes);
  if (const protocol::DtrackFlystick* wand =
          d.frame.find_flystick(options_.mapping.wand_flystick)) {
    const protocol::DtrackEditButtons edit = protocol::dtrack_edit_buttons(options_.mapping, *wand);
    if (edit.undo && !edit_held_.undo) in.tools.push_back(room::ToolId::undo);
    if (edit.redo && !edit_held_.redo) in.tools.push_back(room::ToolId::redo);
    edit_held_ = edit;
  }
  if (in.frame.buttons) {
    buttons_ = in.frame.buttons;
  } else {
    in.frame.buttons = buttons_;  // the wand's Flystick is missing: its buttons are held
  }
  auto line = protocol::write_reply(in.frame);
  if (!line.ok()) {
    ++stats_.refused;
    out.verdict = DtrackVerdict::refused;
    out.problems.push_back(std::move(line).error().within("dtrack frame " + std::to_string(raw)));
    return out;
  }
  in.line = std::move(line).value();
  if (!started_) {
    started_ = true;
    first_ = unwrapped;
  } else if (restart) {
    ++stats_.restarts;
  } else {
    stats_.lost += unwrapped - last_ - 1;
  }
  last_ = unwrapped;
  last_raw_ = raw;
  restart_candidate_.reset();
  in.frame_counter = raw;
  in.time_us = (unwrapped - first_) * period_us_;
  ++stats_.frames;
  stats_.head_untracked += notes.head_untracked;
  stats_.wand_untracked += notes.wand_untracked;
  stats_.bad_rotation += notes.bad_rotation;
  out.verdict = DtrackVerdict::accepted;
  out.input = std::move(in);
  return out;
}

}  // namespace imc::master
