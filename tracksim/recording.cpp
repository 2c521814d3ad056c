#include "tracksim/recording.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

namespace imc::tracksim {

base::Result<TrackingRecording> TrackingRecording::parse(std::string_view text,
                                                         std::string_view source_name,
                                                         const RecordingLimits& limits) {
  using base::ErrorKind;
  const std::string source(source_name);
  if (text.size() > limits.max_bytes) {
    return base::Error{ErrorKind::over_limit,
                       source,
                       {},
                       "recording of " + std::to_string(text.size()) +
                           " bytes exceeds the limit of " + std::to_string(limits.max_bytes) +
                           " bytes"};
  }
  TrackingRecording rec;
  std::size_t pos = 0, line_no = 0;
  std::string line;
  auto fail = [&](std::string what, ErrorKind kind = ErrorKind::syntax) {
    return base::Error{kind, source, base::at_line(line_no), std::move(what)};
  };
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    std::size_t first = 0;
    while (first < raw.size() && (raw[first] == ' ' || raw[first] == '\t')) ++first;
    if (first == raw.size() || raw[first] == '#') continue;
    const std::size_t space = raw.find(' ', first);
    const std::string_view time_text =
        raw.substr(first, space == std::string_view::npos ? raw.size() - first : space - first);
    double t = 0.0;
    const auto [ptr, ec] =
        std::from_chars(time_text.data(), time_text.data() + time_text.size(), t);
    if (ec != std::errc() || ptr != time_text.data() + time_text.size() || !std::isfinite(t) ||
        t < 0.0)
      return fail("expected a time in seconds (>= 0), got '" + std::string(time_text) + "'");
    if (!rec.times_.empty() && t < rec.times_.back())
      return fail("time " + std::string(time_text) + " s comes before the previous line's");
    if (space == std::string_view::npos)
      return fail("expected a tracking reply after the time, got the end of the line");
    if (rec.times_.size() == limits.max_entries)
      return fail("more than " + std::to_string(limits.max_entries) + " replies",
                  ErrorKind::over_limit);
    line.assign(raw.substr(space + 1));
    line += '\n';
    auto reply = protocol::parse_reply(line);
    if (!reply.ok()) return std::move(reply).error().within(source + ":" + std::to_string(line_no));
    reply->id.reset();
    rec.times_.push_back(t);
    rec.frames_.push_back(std::move(reply.value()));
  }
  if (rec.times_.empty())
    return base::Error{ErrorKind::syntax, source, {}, "the recording holds no reply"};
  return rec;
}

protocol::SimSample TrackingRecording::sample(double time_s) const {
  protocol::SimSample out;
  if (times_.empty()) return out;
  const auto next = std::upper_bound(times_.begin(), times_.end(), time_s);
  const std::size_t i =
      next == times_.begin() ? 0 : static_cast<std::size_t>(next - times_.begin()) - 1;
  out.frame = frames_[i];
  return out;
}

}  // namespace imc::tracksim
