#include "protocol/tracking.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace imc::protocol {
namespace {

bool is_name_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}
bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

// What stands at `pos`, quoted for an error message: one character.
std::string got_char(std::string_view s, std::size_t pos) {
  if (pos >= s.size()) return "the end of the line";
  const char c = s[pos];
  if (c == '\n') return "'\\n'";
  if (c == '\r') return "'\\r'";
  if (c == '\t') return "'\\t'";
  if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
    static const char* hex = "0123456789abcdef";
    const auto u = static_cast<unsigned char>(c);
    return std::string("byte 0x") + hex[u >> 4] + hex[u & 15];
  }
  return std::string("'") + c + "'";
}

// What stands at `pos`: a run of printable characters up to a separator (at most 24
// shown), or the single separator character itself.
std::string got_token(std::string_view s, std::size_t pos) {
  std::size_t end = pos;
  while (end < s.size() && end - pos < 24) {
    const char c = s[end];
    if (c == ' ' || c == ',' || c == '[' || c == ']' || static_cast<unsigned char>(c) < 0x21 ||
        static_cast<unsigned char>(c) >= 0x7f)
      break;
    ++end;
  }
  if (end == pos) return got_char(s, pos);
  return "'" + std::string(s.substr(pos, end - pos)) + "'";
}

// A cursor over one reply line with the error it stopped on.
class ReplyParser {
 public:
  ReplyParser(std::string_view line, const TrackingLimits& limits) : s_(line), limits_(limits) {}

  base::Result<TrackingFrame> run();

 private:
  void skip_blanks() {
    while (pos_ < s_.size() && is_blank(s_[pos_])) ++pos_;
  }
  bool fail(std::size_t at, std::string what) {
    error_.emplace(base::ErrorKind::syntax, "tracking reply", base::at_offset(at), std::move(what));
    return false;
  }
  bool parse_id(TrackingFrame& frame);
  bool parse_record(TrackingFrame& frame);
  bool parse_name(std::string_view keyword, std::string& name);
  // `what` names the vector in error messages; built only when one is reported.
  struct What {
    std::string_view keyword, name, part;
    std::string text() const {
      std::string t(keyword);
      t.append(" '").append(name).append("'");
      if (!part.empty()) t.append(" ").append(part);
      return t;
    }
  };
  bool parse_vector(double* out, int n, const What& what);

  std::string_view s_;
  const TrackingLimits& limits_;
  std::size_t pos_ = 0;
  std::optional<base::Error> error_;
};

base::Result<TrackingFrame> ReplyParser::run() {
  using base::ErrorKind;
  if (s_.size() > limits_.max_line_bytes) {
    return base::Error{ErrorKind::over_limit,
                       "tracking reply",
                       {},
                       "line of " + std::to_string(s_.size()) + " bytes exceeds the limit of " +
                           std::to_string(limits_.max_line_bytes) + " bytes"};
  }
  if (s_.empty() || s_.back() != '\n') {
    return base::Error{ErrorKind::syntax, "tracking reply", base::at_offset(s_.size()),
                       "missing final '\\n'"};
  }
  std::size_t digits = 0;
  while (digits < s_.size() && is_digit(s_[digits])) ++digits;
  if (digits == 0) {
    fail(0, "expected a decimal length, got " + got_token(s_, 0));
    return *error_;
  }
  std::uint64_t length = 0;
  const auto [end, ec] = std::from_chars(s_.data(), s_.data() + digits, length);
  (void)end;
  if (ec != std::errc() || digits > 10) {
    fail(0, "length field '" + std::string(s_.substr(0, digits)) + "' is too large");
    return *error_;
  }
  if (digits >= s_.size() || s_[digits] != ' ') {
    fail(digits, "expected ' ' after the length, got " + got_char(s_, digits));
    return *error_;
  }
  const std::size_t body = s_.size() - digits - 1;
  if (length != body) {
    return base::Error{
        ErrorKind::size_mismatch,
        "tracking reply",
        {},
        "length field says " + std::to_string(length) + " bytes, line has " + std::to_string(body)};
  }
  pos_ = digits + 1;
  TrackingFrame frame;
  skip_blanks();
  if (pos_ < s_.size() && s_[pos_] == '#' && !parse_id(frame)) return *error_;
  std::size_t records = 0;
  for (;;) {
    skip_blanks();
    if (pos_ + 1 == s_.size()) break;  // the final '\n'
    if (pos_ + 2 == s_.size() && s_[pos_] == '\r') break;
    if (records == limits_.max_records) {
      fail(pos_, "more than " + std::to_string(limits_.max_records) + " records");
      return *error_;
    }
    if (!parse_record(frame)) return *error_;
    ++records;
  }
  return frame;
}

bool ReplyParser::parse_id(TrackingFrame& frame) {
  ++pos_;  // '#'
  const std::size_t start = pos_;
  while (pos_ < s_.size() && is_digit(s_[pos_])) ++pos_;
  if (pos_ == start)
    return fail(start, "expected a decimal id after '#', got " + got_token(s_, start));
  std::uint64_t id = 0;
  const auto [end, ec] = std::from_chars(s_.data() + start, s_.data() + pos_, id);
  (void)end;
  if (ec != std::errc() || id > std::numeric_limits<std::uint32_t>::max())
    return fail(start, "id " + std::string(s_.substr(start, pos_ - start)) + " exceeds 4294967295");
  if (pos_ < s_.size() && !is_blank(s_[pos_]) && s_[pos_] != '\n' && s_[pos_] != '\r')
    return fail(pos_, "expected ' ' after the id, got " + got_char(s_, pos_));
  frame.id = static_cast<std::uint32_t>(id);
  return true;
}

bool ReplyParser::parse_name(std::string_view keyword, std::string& name) {
  if (pos_ >= s_.size() || !is_blank(s_[pos_]))
    return fail(pos_, "expected ' ' after " + std::string(keyword) + ", got " + got_char(s_, pos_));
  skip_blanks();
  const std::size_t start = pos_;
  while (pos_ < s_.size() && is_name_char(s_[pos_])) ++pos_;
  if (pos_ == start)
    return fail(start, "expected a name ([A-Za-z0-9_]+) after " + std::string(keyword) + ", got " +
                           got_char(s_, start));
  if (pos_ - start > limits_.max_name_bytes)
    return fail(start, std::string(keyword) + " name of " + std::to_string(pos_ - start) +
                           " bytes exceeds the limit of " + std::to_string(limits_.max_name_bytes));
  name.assign(s_.substr(start, pos_ - start));
  return true;
}

bool ReplyParser::parse_vector(double* out, int n, const What& what) {
  ++pos_;  // '['
  for (int i = 0; i < n; ++i) {
    skip_blanks();
    const std::size_t start = pos_;
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == ',' || c == ']' || c == '[' || static_cast<unsigned char>(c) <= 0x20) break;
      ++pos_;
    }
    auto component = [&] {
      return "(component " + std::to_string(i + 1) + " of " + std::to_string(n) + ") in " +
             what.text();
    };
    if (pos_ == start)
      return fail(start, "expected a number " + component() + ", got " + got_char(s_, start));
    const std::string_view text = s_.substr(start, pos_ - start);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec == std::errc::result_out_of_range)
      return fail(start, "number '" + std::string(text) + "' " + component() + " is out of range");
    if (ec != std::errc() || end != text.data() + text.size())
      return fail(start, "expected a number " + component() + ", got '" + std::string(text) + "'");
    if (!std::isfinite(value))
      return fail(start, "number '" + std::string(text) + "' " + component() + " is not finite");
    out[i] = value;
    skip_blanks();
    const bool last = i + 1 == n;
    const char want = last ? ']' : ',';
    if (pos_ >= s_.size() || s_[pos_] != want)
      return fail(pos_, std::string("expected '") + want + "' after component " +
                            std::to_string(i + 1) + " of " + std::to_string(n) + " in " +
                            what.text() + ", got " + got_char(s_, pos_));
    ++pos_;
  }
  return true;
}

bool ReplyParser::parse_record(TrackingFrame& frame) {
  const std::size_t start = pos_;
  while (pos_ < s_.size() && is_name_char(s_[pos_])) ++pos_;
  const std::string_view keyword = s_.substr(start, pos_ - start);
  const bool marker = keyword == "MarkerPos";
  if (!marker && keyword != "Target") {
    pos_ = start;
    return fail(start, "expected 'MarkerPos' or 'Target', got " + got_token(s_, start));
  }
  std::string name;
  if (!parse_name(keyword, name)) return false;
  skip_blanks();
  if (pos_ >= s_.size() || s_[pos_] != '[')
    return fail(pos_, "expected '[' after " + std::string(keyword) + " name '" + name + "', got " +
                          got_char(s_, pos_));

  if (marker) {
    TrackedMarker m{name, {}};
    if (!parse_vector(m.position.data(), 3, {keyword, name, {}})) return false;
    if (name == kJoy0Marker || name == kJoy1Marker) {
      JoystickButtons b = frame.buttons.value_or(JoystickButtons{});
      if (name == kJoy0Marker) {
        b.trigger = m.position[0];
        b.pull_out = m.position[1] != 0.0;
        b.cursor_up = m.position[2] != 0.0;
      } else {
        b.push_in = m.position[0] != 0.0;
        b.cursor_down = m.position[1] != 0.0;
      }
      frame.buttons = b;
    } else {
      frame.other_markers.push_back(std::move(m));
    }
  } else {
    TrackedPose pose;
    if (!parse_vector(pose.position.data(), 3, {keyword, name, "position"})) return false;
    skip_blanks();
    if (pos_ >= s_.size() || s_[pos_] != '[')
      return fail(pos_, "expected '[' before the rotation of " + What{keyword, name, {}}.text() +
                            ", got " + got_char(s_, pos_));
    if (!parse_vector(pose.rotation.data(), 4, {keyword, name, "rotation"})) return false;
    if (name == kGlassesTarget) {
      frame.glasses = pose;
    } else if (name == kJoystickTarget) {
      frame.joystick = pose;
    } else {
      frame.other_targets.push_back({name, pose});  // name is still used in errors below
    }
  }
  if (pos_ < s_.size() && !is_blank(s_[pos_]) && s_[pos_] != '\n' && s_[pos_] != '\r')
    return fail(pos_, "expected ' ' after " + What{keyword, name, {}}.text() + ", got " +
                          got_char(s_, pos_));
  if (pos_ < s_.size() && (s_[pos_] == '\n' || s_[pos_] == '\r') && pos_ + 1 != s_.size() &&
      !(s_[pos_] == '\r' && pos_ + 2 == s_.size()))
    return fail(pos_, "unexpected " + got_char(s_, pos_) + " before the end of the line");
  return true;
}

bool valid_name(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name)
    if (!is_name_char(c)) return false;
  return true;
}

// Shortest fixed-notation text that reads back to the same double.
bool append_number(std::string& out, double v) {
  if (!std::isfinite(v)) return false;
  char buf[400];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (ec != std::errc()) return false;
  out.append(buf, end);
  return true;
}

bool append_vector(std::string& out, const double* v, int n) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i) out += ',';
    if (!append_number(out, v[i])) return false;
  }
  out += ']';
  return true;
}

}  // namespace

base::Result<TrackingFrame> parse_reply(std::string_view line, const TrackingLimits& limits) {
  return ReplyParser(line, limits).run();
}

base::Result<std::string> write_reply(const TrackingFrame& frame) {
  std::optional<base::Error> error;
  auto fail = [&error](std::string what) {
    error.emplace(base::ErrorKind::invalid_argument, "tracking writer", base::Location{},
                  std::move(what));
    return false;
  };
  std::string body;
  auto sep = [&body] {
    if (!body.empty()) body += ' ';
  };
  if (frame.id) body += "#" + std::to_string(*frame.id);
  auto target = [&](std::string_view name, const TrackedPose& pose) {
    if (!valid_name(name)) return fail("bad target name '" + std::string(name) + "'");
    sep();
    body += "Target ";
    body += name;
    body += ' ';
    if (!append_vector(body, pose.position.data(), 3) ||
        !append_vector(body, pose.rotation.data(), 4)) {
      return fail("non-finite number in Target '" + std::string(name) + "'");
    }
    return true;
  };
  auto marker = [&](std::string_view name, const std::array<double, 3>& p) {
    if (!valid_name(name)) return fail("bad marker name '" + std::string(name) + "'");
    sep();
    body += "MarkerPos ";
    body += name;
    body += ' ';
    if (!append_vector(body, p.data(), 3)) {
      return fail("non-finite number in MarkerPos '" + std::string(name) + "'");
    }
    return true;
  };
  if (frame.glasses && !target(kGlassesTarget, *frame.glasses)) return *error;
  if (frame.joystick && !target(kJoystickTarget, *frame.joystick)) return *error;
  for (const auto& t : frame.other_targets)
    if (!target(t.name, t.pose)) return *error;
  if (frame.buttons) {
    const JoystickButtons& b = *frame.buttons;
    if (!marker(kJoy0Marker, {b.trigger, b.pull_out ? 1.0 : 0.0, b.cursor_up ? 1.0 : 0.0}))
      return *error;
    if (!marker(kJoy1Marker, {b.push_in ? 1.0 : 0.0, b.cursor_down ? 1.0 : 0.0, 0.0}))
      return *error;
  }
  for (const auto& m : frame.other_markers)
    if (!marker(m.name, m.position)) return *error;
  body += '\n';
  return std::to_string(body.size()) + " " + body;
}

base::Result<TrackingRequest> parse_request(std::string_view line) {
  using base::ErrorKind;
  constexpr std::size_t kMaxRequest = 64;
  auto fail = [](std::size_t at, std::string what) {
    return base::Error{ErrorKind::syntax, "tracking request", base::at_offset(at), std::move(what)};
  };
  if (line.size() > kMaxRequest) {
    return base::Error{ErrorKind::over_limit,
                       "tracking request",
                       {},
                       "line of " + std::to_string(line.size()) + " bytes exceeds the limit of " +
                           std::to_string(kMaxRequest) + " bytes"};
  }
  if (line.empty() || line.back() != '\n') {
    return base::Error{ErrorKind::syntax, "tracking request", base::at_offset(line.size()),
                       "missing final '\\n'"};
  }
  std::string_view s = line.substr(0, line.size() - 1);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  if (s.substr(0, 3) != "GET" || (s.size() > 3 && !is_blank(s[3])))
    return fail(0, "expected 'GET', got " + got_token(line, 0));
  std::size_t pos = 3;
  while (pos < s.size() && is_blank(s[pos])) ++pos;
  TrackingRequest request;
  if (pos < s.size()) {
    const std::size_t start = pos;
    while (pos < s.size() && is_digit(s[pos])) ++pos;
    if (pos == start)
      return fail(start, "expected a decimal id after 'GET', got " + got_token(line, start));
    std::uint64_t id = 0;
    const auto [end, ec] = std::from_chars(s.data() + start, s.data() + pos, id);
    (void)end;
    if (ec != std::errc() || id > std::numeric_limits<std::uint32_t>::max())
      return fail(start, "id " + std::string(s.substr(start, pos - start)) + " exceeds 4294967295");
    while (pos < s.size() && is_blank(s[pos])) ++pos;
    if (pos < s.size())
      return fail(pos, "expected the end of the line after the id, got " + got_char(line, pos));
    request.id = static_cast<std::uint32_t>(id);
  }
  return request;
}

std::string write_request(const TrackingRequest& request) {
  if (!request.id) return "GET\n";
  return "GET " + std::to_string(*request.id) + "\n";
}

base::Status check_reply_id(const TrackingFrame& reply, std::optional<std::uint32_t> sent_id) {
  if (reply.id == sent_id) return base::Ok{};
  auto mismatch = [](std::string why) {  // the sentence names the reply: no context
    return base::Error{base::ErrorKind::bad_value, {}, {}, std::move(why)};
  };
  if (!sent_id) {
    return mismatch("tracking reply carries id #" + std::to_string(*reply.id) +
                    " but the request had none");
  }
  if (!reply.id)
    return mismatch("tracking reply has no id, request had #" + std::to_string(*sent_id));
  return mismatch("tracking reply id #" + std::to_string(*reply.id) + " does not match request #" +
                  std::to_string(*sent_id));
}

LineReader::LineReader(std::size_t max_line_bytes)
    : max_line_bytes_(max_line_bytes == 0 ? 1 : max_line_bytes) {}

void LineReader::feed(std::string_view bytes) {
  if (start_ > 0 && start_ == pending_.size()) {
    pending_.clear();
    start_ = 0;
  }
  pending_.append(bytes);
}

LineReader::Status LineReader::next(std::string& line) {
  for (;;) {
    const std::size_t available = pending_.size() - start_;
    const std::size_t nl = pending_.find('\n', start_);
    if (discarding_) {
      if (nl == std::string::npos) {
        consumed_ += available;
        pending_.clear();
        start_ = 0;
        return Status::none;
      }
      consumed_ += nl + 1 - start_;
      start_ = nl + 1;
      discarding_ = false;
      continue;
    }
    if (nl != std::string::npos && nl + 1 - start_ <= max_line_bytes_) {
      line.assign(pending_, start_, nl + 1 - start_);
      consumed_ += nl + 1 - start_;
      start_ = nl + 1;
      return Status::line;
    }
    if (nl == std::string::npos && available <= max_line_bytes_) {
      pending_.erase(0, start_);
      start_ = 0;
      return Status::none;
    }
    line = "tracking line at stream byte " + std::to_string(consumed_) + " is longer than " +
           std::to_string(max_line_bytes_) + " bytes: dropped";
    ++dropped_lines_;
    discarding_ = true;
    return Status::overlong;
  }
}

}  // namespace imc::protocol
