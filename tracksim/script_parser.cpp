// The text reader of TrackSimScript (format: docs/tracksim_script.md). Every error
// names the source, the 1-based line, what was expected and what came.
#include <charconv>
#include <cmath>
#include <optional>
#include <system_error>

#include "tracksim/script.h"

namespace imc::tracksim {

class ScriptParser {
 public:
  ScriptParser(std::string_view source, const ScriptLimits& limits)
      : source_(source), limits_(limits) {}

  base::Result<TrackSimScript> run(std::string_view text);

 private:
  // "<source>:<line>: <what>".
  bool fail(std::string what, base::ErrorKind kind = base::ErrorKind::syntax) {
    error_.emplace(kind, std::string(source_), base::at_line(line_), std::move(what));
    return false;
  }
  std::string got(std::size_t i) const {
    if (i >= tokens_.size()) return "the end of the line";
    std::string quoted(1, '\'');  // appended, not "'" + s: gcc 12 -Wrestrict false positive
    quoted.append(tokens_[i]);
    quoted += '\'';
    return quoted;
  }
  bool number(std::size_t i, const std::string& what, double& out);
  bool time(std::size_t i, const std::string& what, double& out);
  bool ordered(double t, double previous, bool has_previous, const std::string& what);
  bool line(std::string_view text);
  bool waypoint(std::vector<Waypoint>& path, const std::string& target);
  bool button(bool pressed);
  bool trigger();
  bool noise();
  bool drop();
  bool hide();
  bool seed();
  bool loop();
  bool drop_target(std::size_t i, DropTarget& out);
  bool end_of_line(std::size_t i, const std::string& what) {
    if (i < tokens_.size()) return fail("unexpected " + got(i) + " after " + what);
    return true;
  }

  std::string_view source_;
  const ScriptLimits& limits_;
  std::size_t line_ = 0;
  std::vector<std::string_view> tokens_;
  bool has_header_ = false;
  std::size_t entries_ = 0;
  double last_button_[4] = {0, 0, 0, 0};
  bool has_button_[4] = {false, false, false, false};
  std::optional<base::Error> error_;
  TrackSimScript script_;
};

namespace {
constexpr const char* kButtonNames[4] = {"pull_out", "cursor_up", "push_in", "cursor_down"};
constexpr double kMaxTimeS = 1e7;        // about 115 days
constexpr double kMaxAngleDeg = 3600.0;  // ten turns
}  // namespace

base::Result<TrackSimScript> ScriptParser::run(std::string_view text) {
  // Errors of the whole text name no line: "<source>: <what>".
  if (text.size() > limits_.max_bytes) {
    return base::Error{base::ErrorKind::over_limit,
                       std::string(source_),
                       {},
                       "script of " + std::to_string(text.size()) + " bytes exceeds the limit of " +
                           std::to_string(limits_.max_bytes) + " bytes"};
  }
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    ++line_;
    if (!line(text.substr(pos, nl - pos))) return std::move(*error_);
    pos = nl + 1;
  }
  if (!has_header_) {
    return base::Error{base::ErrorKind::syntax,
                       std::string(source_),
                       {},
                       "missing the header line 'imc-tracksim-script 1'"};
  }
  return std::move(script_);
}

bool ScriptParser::number(std::size_t i, const std::string& what, double& out) {
  if (i >= tokens_.size())
    return fail("expected a number for " + what + ", got the end of the line");
  const std::string_view t = tokens_[i];
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(out))
    return fail("expected a number for " + what + ", got " + got(i));
  return true;
}

bool ScriptParser::time(std::size_t i, const std::string& what, double& out) {
  if (!number(i, what, out)) return false;
  if (out < 0.0 || out > kMaxTimeS)
    return fail(what + " " + std::string(tokens_[i]) + " is outside 0.." +
                std::to_string(int(kMaxTimeS)) + " s");
  return true;
}

bool ScriptParser::ordered(double t, double previous, bool has_previous, const std::string& what) {
  if (has_previous && t < previous)
    return fail(what + " at " + std::string(tokens_[1]) + " s comes before the previous one");
  if (++entries_ > limits_.max_entries)
    return fail("more than " + std::to_string(limits_.max_entries) + " timed entries",
                base::ErrorKind::over_limit);
  return true;
}

bool ScriptParser::line(std::string_view text) {
  tokens_.clear();
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    if (i >= text.size() || text[i] == '#') break;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' &&
           text[i] != '#')
      ++i;
    tokens_.push_back(text.substr(start, i - start));
  }
  if (tokens_.empty()) return true;
  const std::string_view d = tokens_[0];
  if (!has_header_) {
    if (d != "imc-tracksim-script")
      return fail("expected the header 'imc-tracksim-script 1', got " + got(0));
    if (tokens_.size() < 2 || tokens_[1] != "1")
      return fail("unsupported script version " + got(1) + " (this build reads 1)",
                  base::ErrorKind::bad_version);
    has_header_ = true;
    return end_of_line(2, "the header");
  }
  if (d == "glasses") return waypoint(script_.glasses_, "glasses");
  if (d == "joystick") return waypoint(script_.joystick_, "joystick");
  if (d == "press") return button(true);
  if (d == "release") return button(false);
  if (d == "trigger") return trigger();
  if (d == "noise") return noise();
  if (d == "drop") return drop();
  if (d == "hide") return hide();
  if (d == "seed") return seed();
  if (d == "loop") return loop();
  return fail(
      "unknown directive " + got(0) +
      " (expected glasses, joystick, press, release, trigger, noise, drop, hide, seed or loop)");
}

bool ScriptParser::waypoint(std::vector<Waypoint>& path, const std::string& target) {
  Waypoint w;
  if (!time(1, "the " + target + " time", w.time_s)) return false;
  if (!ordered(w.time_s, path.empty() ? 0.0 : path.back().time_s, !path.empty(),
               target + " waypoint"))
    return false;
  if (tokens_.size() < 3 || tokens_[2] != "pos")
    return fail("expected 'pos' after the " + target + " time, got " + got(2));
  static const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (!number(3 + k, "the " + target + " " + axis[k] + " position", w.pose.position[k]))
      return false;
  w.pose.rotation = path.empty() ? std::array<double, 4>{1, 0, 0, 0} : path.back().pose.rotation;
  bool has_rotation = false, has_interpolation = false;
  std::size_t i = 6;
  while (i < tokens_.size()) {
    const std::string_view k = tokens_[i];
    if (k == "quat" || k == "ypr") {
      if (has_rotation) return fail("the " + target + " orientation is given twice");
      has_rotation = true;
      if (k == "quat") {
        static const char* names[4] = {"w", "x", "y", "z"};
        for (int c = 0; c < 4; ++c)
          if (!number(i + 1 + c, "the " + target + " quaternion " + names[c], w.pose.rotation[c]))
            return false;
        const auto& q = w.pose.rotation;
        const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
        if (n2 < 1.0 - 1e-6 || n2 > 1.0 + 1e-6)
          return fail("the " + target + " quaternion is not unit (|q|^2 = " + std::to_string(n2) +
                      ")");
        i += 5;
      } else {
        static const char* names[3] = {"yaw", "pitch", "roll"};
        double a[3];
        for (int c = 0; c < 3; ++c) {
          if (!number(i + 1 + c, "the " + target + " " + names[c], a[c])) return false;
          if (a[c] < -kMaxAngleDeg || a[c] > kMaxAngleDeg)
            return fail("the " + target + " " + names[c] + " " + std::string(tokens_[i + 1 + c]) +
                        " is outside -3600..3600 degrees");
        }
        w.pose.rotation = ypr_degrees_to_quaternion(a[0], a[1], a[2]);
        i += 4;
      }
    } else if (k == "linear" || k == "smooth") {
      if (has_interpolation) return fail("the " + target + " interpolation is given twice");
      has_interpolation = true;
      w.arrive = k == "smooth" ? Interpolation::smooth : Interpolation::linear;
      ++i;
    } else {
      return fail("unexpected " + got(i) + " in the " + target +
                  " waypoint (expected quat, ypr, linear or smooth)");
    }
  }
  path.push_back(w);
  return true;
}

bool ScriptParser::button(bool pressed) {
  const std::string verb = pressed ? "press" : "release";
  ButtonEvent e;
  e.pressed = pressed;
  if (!time(1, "the " + verb + " time", e.time_s)) return false;
  if (tokens_.size() < 3)
    return fail("expected a button name after the " + verb + " time, got the end of the line");
  e.button = -1;
  for (int b = 0; b < 4; ++b)
    if (tokens_[2] == kButtonNames[b]) e.button = b;
  if (e.button < 0)
    return fail("unknown button " + got(2) +
                " (expected pull_out, cursor_up, push_in or cursor_down)");
  if (!ordered(e.time_s, last_button_[e.button], has_button_[e.button],
               std::string(kButtonNames[e.button]) + " event"))
    return false;
  last_button_[e.button] = e.time_s;
  has_button_[e.button] = true;
  script_.buttons_.push_back(e);
  return end_of_line(3, "the " + verb + " event");
}

bool ScriptParser::trigger() {
  TriggerKey k;
  if (!time(1, "the trigger time", k.time_s)) return false;
  auto& keys = script_.trigger_;
  if (!ordered(k.time_s, keys.empty() ? 0.0 : keys.back().time_s, !keys.empty(), "trigger key"))
    return false;
  if (!number(2, "the trigger value", k.value)) return false;
  if (k.value < 0.0 || k.value > 1.0)
    return fail("trigger value " + std::string(tokens_[2]) + " is outside 0..1");
  keys.push_back(k);
  return end_of_line(3, "the trigger key");
}

bool ScriptParser::noise() {
  std::size_t i = 1;
  if (tokens_.size() < 2)
    return fail("expected 'tremor' or 'tracking' after noise, got the end of the line");
  while (i < tokens_.size()) {
    double* target = nullptr;
    if (tokens_[i] == "tremor") target = &script_.tremor_mm_;
    if (tokens_[i] == "tracking") target = &script_.tracking_noise_mm_;
    if (!target) return fail("expected 'tremor' or 'tracking' after noise, got " + got(i));
    const std::string what = "the " + std::string(tokens_[i]) + " amplitude in mm";
    if (!number(i + 1, what, *target)) return false;
    if (*target < 0.0 || *target > 100.0)
      return fail(what + " " + std::string(tokens_[i + 1]) + " is outside 0..100");
    i += 2;
  }
  return true;
}

bool ScriptParser::drop_target(std::size_t i, DropTarget& out) {
  if (i < tokens_.size()) {
    if (tokens_[i] == "glasses") {
      out = DropTarget::glasses;
      return true;
    }
    if (tokens_[i] == "joystick") {
      out = DropTarget::joystick;
      return true;
    }
    if (tokens_[i] == "reply") {
      out = DropTarget::reply;
      return true;
    }
  }
  return fail("expected glasses, joystick or reply after " + std::string(tokens_[0]) + ", got " +
              got(i));
}

bool ScriptParser::drop() {
  Dropout d;
  if (!drop_target(1, d.what)) return false;
  if (!number(2, "the drop probability", d.probability)) return false;
  if (d.probability < 0.0 || d.probability > 1.0)
    return fail("drop probability " + std::string(tokens_[2]) + " is outside 0..1");
  script_.dropouts_.push_back(d);
  return end_of_line(3, "the drop probability");
}

bool ScriptParser::hide() {
  HiddenSpan h;
  if (!drop_target(1, h.what)) return false;
  if (!time(2, "the hide start", h.from_s) || !time(3, "the hide end", h.to_s)) return false;
  if (h.to_s < h.from_s)
    return fail("hide end " + std::string(tokens_[3]) + " s is before its start " +
                std::string(tokens_[2]) + " s");
  if (++entries_ > limits_.max_entries)
    return fail("more than " + std::to_string(limits_.max_entries) + " timed entries",
                base::ErrorKind::over_limit);
  script_.hidden_.push_back(h);
  return end_of_line(4, "the hide span");
}

bool ScriptParser::seed() {
  if (tokens_.size() < 2) return fail("expected an unsigned integer seed, got the end of the line");
  const std::string_view t = tokens_[1];
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec != std::errc() || end != t.data() + t.size())
    return fail("expected an unsigned integer seed, got " + got(1));
  script_.seed_ = value;
  return end_of_line(2, "the seed");
}

bool ScriptParser::loop() {
  double period = 0.0;
  if (!number(1, "the loop period in s", period)) return false;
  if (period <= 0.0 || period > kMaxTimeS)
    return fail("loop period " + std::string(tokens_[1]) + " s is not in (0, 1e7]");
  script_.loop_s_ = period;
  return end_of_line(2, "the loop period");
}

base::Result<TrackSimScript> TrackSimScript::parse(std::string_view text,
                                                   std::string_view source_name,
                                                   const ScriptLimits& limits) {
  return ScriptParser(source_name, limits).run(text);
}

}  // namespace imc::tracksim
