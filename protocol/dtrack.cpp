#include "protocol/dtrack.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace imc::protocol {
namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}
bool is_kind_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}
bool is_printable(char c) {
  return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f;
}

// `text` quoted for an error message, non-printable bytes as \xNN, at most 24 bytes.
std::string quoted(std::string_view text) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < 24; ++i) {
    const char c = text[i];
    if (is_printable(c)) {
      out += c;
    } else {
      const auto u = static_cast<unsigned char>(c);
      out.append("\\x").append(1, hex[u >> 4]).append(1, hex[u & 15]);
    }
  }
  if (text.size() > 24) out += "...";
  return out + "'";
}

// One line of a datagram: [begin, end) without its "\n" (or "\r\n"); offsets are the
// datagram's.
struct LineSpan {
  std::size_t begin = 0;
  std::size_t end = 0;
};

// "body 2 of 3": which item of a line a message is about (1-based within the line).
struct Item {
  const char* noun;
  std::uint32_t index;
  std::uint32_t count;
  [[nodiscard]] std::string text() const {
    return std::string(noun) + " " + std::to_string(index) + " of " + std::to_string(count);
  }
};

// A cursor over one line of a datagram and the problem it stopped on.
class LineParser {
 public:
  LineParser(std::string_view datagram, LineSpan line, const DtrackLimits& limits)
      : s_(datagram), end_(line.end), pos_(line.begin), limits_(limits) {}

  // After the kind: each parses the rest of its line into `out` or fails (false).
  bool parse_fr(std::uint32_t& out);
  bool parse_ts(double& out);
  bool parse_6dcal(std::uint32_t& out);
  bool parse_6d(std::vector<DtrackBody>& out);
  bool parse_6df2(DtrackFlysticks& out);
  bool parse_3d(std::vector<DtrackMarker>& out);

  void set_pos(std::size_t pos) { pos_ = pos; }
  [[nodiscard]] std::size_t error_offset() const { return error_at_; }
  [[nodiscard]] const std::string& error_detail() const { return error_; }
  [[nodiscard]] bool error_is_limit() const { return error_limit_; }

 private:
  struct Token {
    std::string_view text;
    std::size_t at = 0;
  };
  static constexpr std::size_t kMaxBlock = 64;
  struct Block {
    std::array<Token, kMaxBlock> tokens{};
    std::size_t size = 0;
    std::size_t at = 0;  // the '['
  };

  bool fail(std::size_t at, std::string detail, bool limit = false) {
    error_at_ = at;
    error_ = std::move(detail);
    error_limit_ = limit;
    return false;
  }
  void skip_blanks() {
    while (pos_ < end_ && is_blank(s_[pos_])) ++pos_;
  }
  // What stands at `at`: a token up to a blank or bracket, or one bracket.
  [[nodiscard]] std::string got(std::size_t at) const {
    if (at >= end_) return "the end of the line";
    std::size_t e = at;
    while (e < end_ && !is_blank(s_[e]) && s_[e] != '[' && s_[e] != ']') ++e;
    if (e == at) ++e;
    return quoted(s_.substr(at, e - at));
  }
  bool read_token(Token& t);
  bool read_uint(std::uint32_t& out, const std::string& what);
  bool read_count(std::uint32_t& out, const char* noun);
  bool read_block(Block& b, std::string_view name, const Item& item);
  bool block_size(const Block& b, std::size_t want, std::string_view name, const Item& item);
  bool to_uint(const Token& t, std::uint32_t& out, std::string_view field, const Item& item);
  bool to_double(const Token& t, double& out, std::string_view field, const Item& item);
  bool to_word(const Token& t, std::uint32_t& out, std::string_view field, const Item& item);
  bool to_vec3(const Block& b, std::size_t first, DtrackVec3& out, std::string_view field,
               const Item& item);
  bool to_rotation(const Block& b, DtrackRotation& out, const Item& item);
  bool end_of_line();
  bool parse_flystick(DtrackFlystick& f, const Item& item);

  std::string_view s_;
  std::size_t end_;
  std::size_t pos_;
  const DtrackLimits& limits_;
  std::size_t last_at_ = 0;  // where read_uint's number started
  std::size_t error_at_ = 0;
  std::string error_;
  bool error_limit_ = false;
};

bool LineParser::read_token(Token& t) {
  skip_blanks();
  const std::size_t start = pos_;
  while (pos_ < end_ && !is_blank(s_[pos_]) && s_[pos_] != '[' && s_[pos_] != ']') ++pos_;
  t = {s_.substr(start, pos_ - start), start};
  return pos_ > start;
}

bool LineParser::read_uint(std::uint32_t& out, const std::string& what) {
  if (pos_ >= end_ || !is_blank(s_[pos_]))
    return fail(pos_, "expected ' ' before the " + what + ", got " + got(pos_));
  Token t;
  if (!read_token(t)) return fail(t.at, "expected the " + what + ", got " + got(t.at));
  last_at_ = t.at;
  const auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), out);
  if (ec != std::errc() || end != t.text.data() + t.text.size())
    return fail(t.at, "expected an unsigned 32-bit " + what + ", got " + quoted(t.text));
  return true;
}

bool LineParser::read_count(std::uint32_t& out, const char* noun) {
  if (!read_uint(out, std::string(noun) + " count")) return false;
  if (out > limits_.max_items) {
    return fail(last_at_,
                std::string(noun) + " count " + std::to_string(out) + " exceeds the limit of " +
                    std::to_string(limits_.max_items),
                true);
  }
  return true;
}

bool LineParser::read_block(Block& b, std::string_view name, const Item& item) {
  skip_blanks();
  if (pos_ >= end_ || s_[pos_] != '[') {
    return fail(pos_, "expected '[' before the " + std::string(name) + " of " + item.text() +
                          ", got " + got(pos_));
  }
  b.at = pos_++;
  b.size = 0;
  for (;;) {
    skip_blanks();
    if (pos_ < end_ && s_[pos_] == ']') {
      ++pos_;
      return true;
    }
    if (pos_ >= end_ || s_[pos_] == '[') {
      return fail(pos_, "expected ']' to close the " + std::string(name) + " of " + item.text() +
                            ", got " + got(pos_));
    }
    if (b.size == kMaxBlock) {
      return fail(pos_,
                  "more than " + std::to_string(kMaxBlock) + " values in the " + std::string(name) +
                      " of " + item.text(),
                  true);
    }
    read_token(b.tokens[b.size++]);
  }
}

bool LineParser::block_size(const Block& b, std::size_t want, std::string_view name,
                            const Item& item) {
  if (b.size == want) return true;
  return fail(b.at, "expected " + std::to_string(want) + " values in the " + std::string(name) +
                        " of " + item.text() + ", got " + std::to_string(b.size));
}

bool LineParser::to_uint(const Token& t, std::uint32_t& out, std::string_view field,
                         const Item& item) {
  const auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), out);
  if (ec == std::errc() && end == t.text.data() + t.text.size()) return true;
  return fail(t.at, "expected an unsigned 32-bit " + std::string(field) + " of " + item.text() +
                        ", got " + quoted(t.text));
}

bool LineParser::to_double(const Token& t, double& out, std::string_view field, const Item& item) {
  const char* first = t.text.data();
  const char* last = first + t.text.size();
  const auto [end, ec] = std::from_chars(first, last, out);
  const std::string where = std::string(field) + " of " + item.text();
  if (ec == std::errc::result_out_of_range)
    return fail(t.at, "number " + quoted(t.text) + " for the " + where + " is out of range");
  if (ec != std::errc() || end != last)
    return fail(t.at, "expected a number for the " + where + ", got " + quoted(t.text));
  if (!std::isfinite(out))
    return fail(t.at, "number " + quoted(t.text) + " for the " + where + " is not finite");
  return true;
}

// A button word: 32 bits as DTrack prints them, unsigned or (bit 31 set) as a signed int.
bool LineParser::to_word(const Token& t, std::uint32_t& out, std::string_view field,
                         const Item& item) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
  if (ec == std::errc() && end == t.text.data() + t.text.size() &&
      v >= std::numeric_limits<std::int32_t>::min() &&
      v <= static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) {
    out = static_cast<std::uint32_t>(v);
    return true;
  }
  return fail(t.at, "expected a 32-bit " + std::string(field) + " of " + item.text() + ", got " +
                        quoted(t.text));
}

bool LineParser::to_vec3(const Block& b, std::size_t first, DtrackVec3& out, std::string_view field,
                         const Item& item) {
  static const char* axis[] = {" x", " y", " z"};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!to_double(b.tokens[first + i], out[i], std::string(field) + axis[i], item)) return false;
  }
  return true;
}

bool LineParser::to_rotation(const Block& b, DtrackRotation& out, const Item& item) {
  if (!block_size(b, 9, "rotation", item)) return false;
  static const char* names[] = {"rotation b0", "rotation b1", "rotation b2",
                                "rotation b3", "rotation b4", "rotation b5",
                                "rotation b6", "rotation b7", "rotation b8"};
  for (std::size_t i = 0; i < 9; ++i)
    if (!to_double(b.tokens[i], out[i], names[i], item)) return false;
  return true;
}

bool LineParser::end_of_line() {
  skip_blanks();
  if (pos_ == end_) return true;
  return fail(pos_, "expected the end of the line, got " + got(pos_));
}

bool LineParser::parse_fr(std::uint32_t& out) {
  return read_uint(out, "frame counter") && end_of_line();
}

bool LineParser::parse_6dcal(std::uint32_t& out) {
  return read_uint(out, "number of calibrated bodies") && end_of_line();
}

bool LineParser::parse_ts(double& out) {
  if (pos_ >= end_ || !is_blank(s_[pos_]))
    return fail(pos_, "expected ' ' before the timestamp, got " + got(pos_));
  Token t;
  if (!read_token(t)) return fail(t.at, "expected the timestamp, got " + got(t.at));
  const auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), out);
  if (ec != std::errc() || end != t.text.data() + t.text.size() || !std::isfinite(out))
    return fail(t.at, "expected the timestamp in seconds, got " + quoted(t.text));
  if (out < 0.0) return fail(t.at, "timestamp " + quoted(t.text) + " is negative");
  return end_of_line();
}

bool LineParser::parse_6d(std::vector<DtrackBody>& out) {
  std::uint32_t n = 0;
  if (!read_count(n, "body")) return false;
  out.reserve(n);
  Block b;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Item item{"body", i + 1, n};
    DtrackBody body;
    if (!read_block(b, "id and quality", item) || !block_size(b, 2, "id and quality", item) ||
        !to_uint(b.tokens[0], body.id, "id", item) ||
        !to_double(b.tokens[1], body.quality, "quality", item))
      return false;
    if (!read_block(b, "position", item)) return false;
    if (b.size != 3 && b.size != 6) {
      return fail(b.at, "expected 3 or 6 values in the position of " + item.text() + ", got " +
                            std::to_string(b.size));
    }
    if (!to_vec3(b, 0, body.position_mm, "position", item)) return false;
    if (b.size == 6) {
      DtrackVec3 angles{};
      if (!to_double(b.tokens[3], angles[0], "angle eta", item) ||
          !to_double(b.tokens[4], angles[1], "angle theta", item) ||
          !to_double(b.tokens[5], angles[2], "angle phi", item))
        return false;
      body.angles_deg = angles;
    }
    if (!read_block(b, "rotation", item) || !to_rotation(b, body.rotation, item)) return false;
    out.push_back(body);
  }
  return end_of_line();
}

bool LineParser::parse_flystick(DtrackFlystick& f, const Item& item) {
  Block b;
  constexpr std::string_view kHead = "id, quality, button and axis counts";
  if (!read_block(b, kHead, item) || !block_size(b, 4, kHead, item) ||
      !to_uint(b.tokens[0], f.id, "id", item) ||
      !to_double(b.tokens[1], f.quality, "quality", item) ||
      !to_uint(b.tokens[2], f.button_count, "button count", item))
    return false;
  std::uint32_t axes = 0;
  if (!to_uint(b.tokens[3], axes, "axis count", item)) return false;
  if (f.button_count > limits_.max_buttons) {
    return fail(b.tokens[2].at,
                "button count " + std::to_string(f.button_count) + " of " + item.text() +
                    " exceeds the limit of " + std::to_string(limits_.max_buttons),
                true);
  }
  if (axes > limits_.max_axes) {
    return fail(b.tokens[3].at,
                "axis count " + std::to_string(axes) + " of " + item.text() +
                    " exceeds the limit of " + std::to_string(limits_.max_axes),
                true);
  }
  if (!read_block(b, "position", item) || !block_size(b, 3, "position", item) ||
      !to_vec3(b, 0, f.position_mm, "position", item))
    return false;
  if (!read_block(b, "rotation", item) || !to_rotation(b, f.rotation, item)) return false;
  const std::size_t words = (f.button_count + 31) / 32;
  if (!read_block(b, "buttons and joystick", item)) return false;
  if (b.size != words + axes) {
    return fail(b.at, "expected " + std::to_string(words) + " button word(s) and " +
                          std::to_string(axes) + " axis value(s) in the buttons and joystick of " +
                          item.text() + ", got " + std::to_string(b.size) + " values");
  }
  f.button_words.resize(words);
  for (std::size_t w = 0; w < words; ++w) {
    if (!to_word(b.tokens[w], f.button_words[w], "button word " + std::to_string(w + 1), item))
      return false;
  }
  f.joystick.resize(axes);
  for (std::size_t a = 0; a < axes; ++a) {
    if (!to_double(b.tokens[words + a], f.joystick[a], "axis " + std::to_string(a), item))
      return false;
  }
  return true;
}

bool LineParser::parse_6df2(DtrackFlysticks& out) {
  if (!read_uint(out.calibrated, "number of calibrated Flysticks")) return false;
  std::uint32_t n = 0;
  if (!read_count(n, "Flystick")) return false;
  out.sticks.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    DtrackFlystick f;
    if (!parse_flystick(f, Item{"Flystick", i + 1, n})) return false;
    out.sticks.push_back(std::move(f));
  }
  return end_of_line();
}

bool LineParser::parse_3d(std::vector<DtrackMarker>& out) {
  std::uint32_t n = 0;
  if (!read_count(n, "marker")) return false;
  out.reserve(n);
  Block b;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Item item{"marker", i + 1, n};
    DtrackMarker m;
    if (!read_block(b, "id and quality", item) || !block_size(b, 2, "id and quality", item) ||
        !to_uint(b.tokens[0], m.id, "id", item) ||
        !to_double(b.tokens[1], m.quality, "quality", item) || !read_block(b, "position", item) ||
        !block_size(b, 3, "position", item) || !to_vec3(b, 0, m.position_mm, "position", item))
      return false;
    out.push_back(m);
  }
  return end_of_line();
}

enum class Kind : std::uint8_t { fr, ts, cal6d, six_d, six_df2, three_d, other };

Kind kind_of(std::string_view name) {
  if (name == "fr") return Kind::fr;
  if (name == "ts") return Kind::ts;
  if (name == "6dcal") return Kind::cal6d;
  if (name == "6d") return Kind::six_d;
  if (name == "6df2") return Kind::six_df2;
  if (name == "3d") return Kind::three_d;
  return Kind::other;
}

// The lines of a datagram (without trailing NULs), blank ones left out.
std::vector<LineSpan> split_lines(std::string_view d) {
  std::vector<LineSpan> lines;
  std::size_t at = 0;
  while (at < d.size()) {
    std::size_t nl = d.find('\n', at);
    const std::size_t next = nl == std::string_view::npos ? d.size() : nl + 1;
    std::size_t end = nl == std::string_view::npos ? d.size() : nl;
    if (end > at && d[end - 1] == '\r') --end;
    std::size_t first = at;
    while (first < end && is_blank(d[first])) ++first;
    if (first < end) lines.push_back({at, end});
    at = next;
  }
  return lines;
}

// The whole datagram: the first `fr` line is read first, so that every error (also of
// the lines before it) names the frame.
class DatagramParser {
 public:
  DatagramParser(std::string_view d, const DtrackLimits& limits) : d_(d), limits_(limits) {}
  DtrackDatagram run();

 private:
  struct Head {
    std::string_view kind;
    std::size_t rest = 0;  // just after the kind
  };
  // The line's kind, or an error (false) for a line that starts with none.
  bool read_kind(LineSpan line, Head& head);
  void parse_line(LineSpan line, const Head& head, Kind kind);
  void add_error(std::string_view kind, std::size_t at, std::string detail, bool limit) {
    std::string context = "dtrack ";
    context.append(kind.empty() ? std::string_view("line") : kind);
    if (!kind.empty()) context.append(" line");
    context.append(label_);
    out_.skipped_lines.emplace_back(limit ? base::ErrorKind::over_limit : base::ErrorKind::syntax,
                                    std::move(context), base::at_offset(at), std::move(detail));
  }

  std::string_view d_;
  const DtrackLimits& limits_;
  DtrackDatagram out_;
  std::string label_;  // " (frame N)" or " (no frame counter)"
  std::array<bool, 7> seen_{};
};

bool DatagramParser::read_kind(LineSpan line, Head& head) {
  std::size_t e = line.begin;
  while (e < line.end && is_kind_char(d_[e])) ++e;
  head = {d_.substr(line.begin, e - line.begin), e};
  if (e == line.begin) {
    std::size_t t = e;
    while (t < line.end && !is_blank(d_[t])) ++t;
    add_error({}, line.begin,
              "expected a line kind ([A-Za-z0-9_]+), got " +
                  quoted(d_.substr(line.begin, std::max<std::size_t>(1, t - line.begin))),
              false);
    return false;
  }
  if (head.kind.size() > limits_.max_kind_bytes) {
    add_error({}, line.begin,
              "line kind of " + std::to_string(head.kind.size()) + " bytes exceeds the limit of " +
                  std::to_string(limits_.max_kind_bytes),
              true);
    return false;
  }
  if (e < line.end && !is_blank(d_[e])) {
    add_error({}, e,
              "expected ' ' after the line kind " + quoted(head.kind) + ", got " +
                  quoted(d_.substr(e, 1)),
              false);
    return false;
  }
  return true;
}

void DatagramParser::parse_line(LineSpan line, const Head& head, Kind kind) {
  auto& seen = seen_[static_cast<std::size_t>(kind)];
  if (kind != Kind::other && seen) {
    add_error(head.kind, line.begin,
              "a second " + std::string(head.kind) + " line in the datagram (the first counts)",
              false);
    return;
  }
  seen = true;
  LineParser p(d_, line, limits_);
  p.set_pos(head.rest);
  DtrackFrame& f = out_.frame;
  bool ok = true;
  switch (kind) {
    case Kind::fr: {
      std::uint32_t v = 0;
      if ((ok = p.parse_fr(v))) f.frame_counter = v;
      break;
    }
    case Kind::ts: {
      double v = 0;
      if ((ok = p.parse_ts(v))) f.timestamp_s = v;
      break;
    }
    case Kind::cal6d: {
      std::uint32_t v = 0;
      if ((ok = p.parse_6dcal(v))) f.calibrated_bodies = v;
      break;
    }
    case Kind::six_d: {
      std::vector<DtrackBody> v;
      if ((ok = p.parse_6d(v))) f.bodies = std::move(v);
      break;
    }
    case Kind::six_df2: {
      DtrackFlysticks v;
      if ((ok = p.parse_6df2(v))) f.flysticks = std::move(v);
      break;
    }
    case Kind::three_d: {
      std::vector<DtrackMarker> v;
      if ((ok = p.parse_3d(v))) f.markers = std::move(v);
      break;
    }
    case Kind::other:
      f.ignored.emplace_back(head.kind);
      break;
  }
  if (!ok) add_error(head.kind, p.error_offset(), p.error_detail(), p.error_is_limit());
}

DtrackDatagram DatagramParser::run() {
  const std::vector<LineSpan> lines = split_lines(d_);
  // The frame counter first (the first fr line), for the labels of every error.
  std::size_t fr_line = lines.size();
  for (std::size_t i = 0; i < lines.size() && fr_line == lines.size(); ++i) {
    const std::size_t b = lines[i].begin;
    if (lines[i].end - b >= 2 && d_[b] == 'f' && d_[b + 1] == 'r' &&
        (lines[i].end - b == 2 || is_blank(d_[b + 2]))) {
      fr_line = i;
      LineParser p(d_, lines[i], limits_);
      p.set_pos(b + 2);
      std::uint32_t v = 0;
      if (p.parse_fr(v)) out_.frame.frame_counter = v;
    }
  }
  label_ = out_.frame.frame_counter ? " (frame " + std::to_string(*out_.frame.frame_counter) + ")"
                                    : std::string(" (no frame counter)");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    Head head;
    if (!read_kind(lines[i], head)) continue;
    const Kind kind = kind_of(head.kind);
    if (i == fr_line) {
      // Parsed above; parsed again only for its error, in its place among the others.
      out_.frame.frame_counter.reset();
    }
    parse_line(lines[i], head, kind);
  }
  return std::move(out_);
}

// Shortest text that reads back to the same binary64.
bool append_number(std::string& out, double v) {
  if (!std::isfinite(v)) return false;
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) return false;
  out.append(buf, end);
  return true;
}

bool append_numbers(std::string& out, const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ' ';
    if (!append_number(out, v[i])) return false;
  }
  return true;
}

base::Error writer_error(std::string what) {
  return base::Error{base::ErrorKind::invalid_argument, "dtrack writer", {}, std::move(what)};
}

base::Status write_flystick(std::string& out, const DtrackFlystick& f, std::size_t index) {
  const std::string name = "Flystick " + std::to_string(index + 1);
  if (f.button_words.size() != (static_cast<std::size_t>(f.button_count) + 31) / 32) {
    return writer_error(name + ": " + std::to_string(f.button_words.size()) +
                        " button word(s) for " + std::to_string(f.button_count) + " buttons");
  }
  out += '[';
  out += std::to_string(f.id);
  out += ' ';
  bool ok = append_number(out, f.quality);
  out += ' ';
  out += std::to_string(f.button_count);
  out += ' ';
  out += std::to_string(f.joystick.size());
  out += "][";
  ok = ok && append_numbers(out, f.position_mm.data(), 3);
  out += "][";
  ok = ok && append_numbers(out, f.rotation.data(), 9);
  out += "][";
  for (std::size_t w = 0; w < f.button_words.size(); ++w) {
    if (w) out += ' ';
    out += std::to_string(f.button_words[w]);
  }
  if (!f.button_words.empty() && !f.joystick.empty()) out += ' ';
  ok = ok && append_numbers(out, f.joystick.data(), f.joystick.size());
  out += ']';
  if (!ok) return writer_error("non-finite number in " + name);
  return base::Ok{};
}

}  // namespace

bool DtrackFlystick::button(std::uint32_t index) const {
  if (index >= button_count || index / 32 >= button_words.size()) return false;
  return (button_words[index / 32] >> (index % 32)) & 1u;
}

const DtrackBody* DtrackFrame::find_body(std::uint32_t id) const {
  if (!bodies) return nullptr;
  for (const auto& b : *bodies)
    if (b.id == id) return &b;
  return nullptr;
}

const DtrackFlystick* DtrackFrame::find_flystick(std::uint32_t id) const {
  if (!flysticks) return nullptr;
  for (const auto& f : flysticks->sticks)
    if (f.id == id) return &f;
  return nullptr;
}

base::Result<DtrackDatagram> parse_dtrack(std::string_view datagram, const DtrackLimits& limits) {
  if (datagram.size() > limits.max_datagram_bytes) {
    return base::Error{base::ErrorKind::over_limit,
                       "dtrack datagram",
                       {},
                       "size",
                       std::to_string(limits.max_datagram_bytes),
                       std::to_string(datagram.size())};
  }
  while (!datagram.empty() && datagram.back() == '\0') datagram.remove_suffix(1);
  return DatagramParser(datagram, limits).run();
}

base::Result<std::string> write_dtrack(const DtrackFrame& frame) {
  std::string out;
  if (frame.frame_counter) out += "fr " + std::to_string(*frame.frame_counter) + "\r\n";
  if (frame.timestamp_s) {
    if (!(*frame.timestamp_s >= 0.0)) return writer_error("timestamp is negative or not finite");
    out += "ts ";
    if (!append_number(out, *frame.timestamp_s)) return writer_error("timestamp is not finite");
    out += "\r\n";
  }
  if (frame.calibrated_bodies) out += "6dcal " + std::to_string(*frame.calibrated_bodies) + "\r\n";
  if (frame.flysticks) {
    out += "6df2 " + std::to_string(frame.flysticks->calibrated) + " " +
           std::to_string(frame.flysticks->sticks.size());
    for (std::size_t i = 0; i < frame.flysticks->sticks.size(); ++i) {
      out += ' ';
      if (auto w = write_flystick(out, frame.flysticks->sticks[i], i); !w) return w.error();
    }
    out += "\r\n";
  }
  if (frame.bodies) {
    out += "6d " + std::to_string(frame.bodies->size());
    for (std::size_t i = 0; i < frame.bodies->size(); ++i) {
      const DtrackBody& b = (*frame.bodies)[i];
      out += " [" + std::to_string(b.id) + " ";
      bool ok = append_number(out, b.quality);
      out += "][";
      ok = ok && append_numbers(out, b.position_mm.data(), 3);
      if (b.angles_deg) {
        out += ' ';
        ok = ok && append_numbers(out, b.angles_deg->data(), 3);
      }
      out += "][";
      ok = ok && append_numbers(out, b.rotation.data(), 9);
      out += ']';
      if (!ok) return writer_error("non-finite number in body " + std::to_string(i + 1));
    }
    out += "\r\n";
  }
  if (frame.markers) {
    out += "3d " + std::to_string(frame.markers->size());
    for (std::size_t i = 0; i < frame.markers->size(); ++i) {
      const DtrackMarker& m = (*frame.markers)[i];
      out += " [" + std::to_string(m.id) + " ";
      bool ok = append_number(out, m.quality);
      out += "][";
      ok = ok && append_numbers(out, m.position_mm.data(), 3);
      out += ']';
      if (!ok) return writer_error("non-finite number in marker " + std::to_string(i + 1));
    }
    out += "\r\n";
  }
  return out;
}

}  // namespace imc::protocol
