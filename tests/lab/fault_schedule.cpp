#include "fault_schedule.h"  // beside it

#include <algorithm>
#include <charconv>
#include <sstream>

namespace imc::lab {

namespace {

base::Error line_error(const std::string& name, std::size_t line, std::string why) {
  return base::Error{base::ErrorKind::syntax, name, base::at_line(line), std::move(why)};
}

// "2", "0.25", "10.5" seconds -> microseconds; no sign, no exponent.
std::optional<std::int64_t> seconds_us(const std::string& t) {
  const auto dot = t.find('.');
  const std::string whole = t.substr(0, dot);
  std::string frac = dot == std::string::npos ? "" : t.substr(dot + 1);
  if (whole.empty() || frac.size() > 6) return std::nullopt;
  std::int64_t s = 0, f = 0;
  auto ok = [](const std::string& d, std::int64_t& v) {
    const auto r = std::from_chars(d.data(), d.data() + d.size(), v);
    return r.ec == std::errc() && r.ptr == d.data() + d.size();
  };
  if (!ok(whole, s) || s < 0 || s > 1000000) return std::nullopt;
  if (!frac.empty()) {
    frac.resize(6, '0');
    if (!ok(frac, f) || f < 0) return std::nullopt;
  }
  return s * 1000000 + f;
}

// "12.5" percent -> parts per million (0..100 %).
std::optional<std::uint32_t> percent_ppm(const std::string& p) {
  const auto us = seconds_us(p);  // the same fixed-point digits: 1 % = 1000000 "us"
  if (!us || *us > 100 * 1000000LL) return std::nullopt;
  return static_cast<std::uint32_t>(*us / 100);
}

std::optional<std::uint64_t> rate_bits(const std::string& r) {
  struct Unit {
    const char* suffix;
    std::uint64_t scale;
  };
  for (const Unit u :
       {Unit{"gbit", 1000000000ull}, Unit{"mbit", 1000000ull}, Unit{"kbit", 1000ull}}) {
    const std::string suffix = u.suffix;
    if (r.size() <= suffix.size() || r.compare(r.size() - suffix.size(), suffix.size(), suffix))
      continue;
    std::uint64_t v = 0;
    const char* end = r.data() + r.size() - suffix.size();
    const auto res = std::from_chars(r.data(), end, v);
    if (res.ec != std::errc() || res.ptr != end || v == 0 || v > 100000) return std::nullopt;
    return v * u.scale;
  }
  return std::nullopt;
}

std::optional<FaultKind> kind_of(const std::string& k) {
  if (k == "delay") return FaultKind::delay;
  if (k == "loss") return FaultKind::loss;
  if (k == "dup") return FaultKind::duplicate;
  if (k == "stall") return FaultKind::stall;
  if (k == "partition") return FaultKind::partition;
  if (k == "reset") return FaultKind::reset;
  if (k == "rate") return FaultKind::rate;
  if (k == "corrupt") return FaultKind::corrupt;
  return std::nullopt;
}

// The arguments after KIND; an empty string when they fit, else what is wrong.
std::string read_args(Fault& f, const std::vector<std::string>& a) {
  auto count = [&](std::size_t lo, std::size_t hi) { return a.size() >= lo && a.size() <= hi; };
  switch (f.kind) {
    case FaultKind::delay: {
      if (!count(1, 2)) return "delay takes MS [JITTER_MS]";
      const auto d = seconds_us(a[0]);
      const auto j = a.size() == 2 ? seconds_us(a[1]) : std::optional<std::int64_t>(0);
      if (!d || !j) return "delay: milliseconds expected, got '" + a[0] + "'";
      f.delay_us = *d / 1000;
      f.jitter_us = *j / 1000;
      if (f.jitter_us > f.delay_us) return "delay: jitter above the delay";
      return "";
    }
    case FaultKind::loss:
    case FaultKind::duplicate:
    case FaultKind::corrupt: {
      if (!count(1, 1)) return "loss, dup and corrupt take PERCENT";
      const auto p = percent_ppm(a[0]);
      if (!p) return "a percentage 0..100 expected, got '" + a[0] + "'";
      f.ppm = *p;
      return "";
    }
    case FaultKind::rate: {
      if (!count(1, 1)) return "rate takes RATE";
      const auto b = rate_bits(a[0]);
      if (!b) return "a rate like 800kbit, 100mbit or 1gbit expected, got '" + a[0] + "'";
      f.bits_per_s = *b;
      return "";
    }
    case FaultKind::stall:
    case FaultKind::partition:
    case FaultKind::reset:
      return a.empty() ? "" : "this fault takes no arguments";
  }
  return "";
}

}  // namespace

base::Result<Schedule> parse_schedule(std::string_view text, const std::string& name) {
  Schedule s;
  std::istringstream in{std::string(text)};
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty()) continue;
    if (w.size() < 3) return line_error(name, number, "expected FROM UNTIL KIND [ARGS]");
    Fault f;
    const auto from = seconds_us(w[0]);
    if (!from) return line_error(name, number, "FROM: seconds expected, got '" + w[0] + "'");
    f.from_us = *from;
    if (w[1] != "-") {
      const auto until = seconds_us(w[1]);
      if (!until)
        return line_error(name, number, "UNTIL: seconds or - expected, got '" + w[1] + "'");
      if (*until <= f.from_us) return line_error(name, number, "UNTIL is not after FROM");
      f.until_us = *until;
    }
    const auto kind = kind_of(w[2]);
    if (!kind) return line_error(name, number, "unknown fault '" + w[2] + "'");
    f.kind = *kind;
    if (const std::string why = read_args(f, {w.begin() + 3, w.end()}); !why.empty())
      return line_error(name, number, why);
    s.faults.push_back(f);
  }
  return s;
}

Active active_at(const Schedule& s, std::int64_t t) {
  Active a;
  for (const Fault& f : s.faults) {
    if (t < f.from_us || t >= f.until_us) continue;
    switch (f.kind) {
      case FaultKind::delay:
        if (f.delay_us > a.delay_us) {
          a.delay_us = f.delay_us;
          a.jitter_us = f.jitter_us;
        }
        break;
      case FaultKind::loss:
        a.loss_ppm = std::max(a.loss_ppm, f.ppm);
        break;
      case FaultKind::duplicate:
        a.dup_ppm = std::max(a.dup_ppm, f.ppm);
        break;
      case FaultKind::corrupt:
        a.corrupt_ppm = std::max(a.corrupt_ppm, f.ppm);
        break;
      case FaultKind::stall:
        a.stalled = true;
        break;
      case FaultKind::partition:
        a.partitioned = true;
        break;
      case FaultKind::reset:
        break;
      case FaultKind::rate:
        if (a.bits_per_s == 0 || f.bits_per_s < a.bits_per_s) a.bits_per_s = f.bits_per_s;
        break;
    }
  }
  return a;
}

std::int64_t released_at(const Schedule& s, std::int64_t t) {
  for (bool moved = true; moved;) {
    moved = false;
    for (const Fault& f : s.faults) {
      const bool holds = f.kind == FaultKind::stall || f.kind == FaultKind::partition;
      if (holds && t >= f.from_us && t < f.until_us) {
        t = f.until_us;  // kForever: held for good
        moved = true;
      }
    }
  }
  return t;
}

std::optional<std::int64_t> next_reset_after(const Schedule& s, std::int64_t after) {
  std::optional<std::int64_t> next;
  for (const Fault& f : s.faults)
    if (f.kind == FaultKind::reset && f.from_us > after && (!next || f.from_us < *next))
      next = f.from_us;
  return next;
}

std::int64_t LinkModel::delayed(std::int64_t t, const Active& a) {
  std::int64_t d = a.delay_us;
  if (a.jitter_us > 0)
    d += static_cast<std::int64_t>(rng_.between(0, static_cast<std::uint64_t>(2 * a.jitter_us))) -
         a.jitter_us;
  return t + d;
}

std::int64_t LinkModel::serialised(std::int64_t due, std::size_t bytes, const Active& a) {
  if (a.bits_per_s == 0) return due;
  const std::int64_t start = std::max(due, link_free_us_);
  const auto tx = static_cast<std::int64_t>(
      (static_cast<std::uint64_t>(bytes) * 8ull * 1000000ull) / a.bits_per_s);
  link_free_us_ = start + tx;
  return link_free_us_;
}

std::vector<std::int64_t> LinkModel::datagram(std::int64_t t, std::size_t bytes) {
  const Active a = active_at(*s_, t);
  if (a.partitioned || (a.loss_ppm > 0 && rng_.chance_ppm(a.loss_ppm))) {
    ++lost_;
    return {};
  }
  std::vector<std::int64_t> out;
  const int copies = a.dup_ppm > 0 && rng_.chance_ppm(a.dup_ppm) ? 2 : 1;
  if (copies == 2) ++duplicated_;
  for (int c = 0; c < copies; ++c)
    out.push_back(serialised(released_at(*s_, delayed(t, a)), bytes, a));
  return out;
}

std::int64_t LinkModel::stream(std::int64_t t, std::size_t bytes) {
  const Active a = active_at(*s_, t);
  std::int64_t due = released_at(*s_, std::max(delayed(t, a), last_stream_us_));
  due = released_at(*s_, serialised(due, bytes, a));
  last_stream_us_ = due;
  return due;
}

std::optional<std::size_t> LinkModel::corrupt_at(std::int64_t t, std::size_t bytes) {
  const Active a = active_at(*s_, t);
  if (bytes == 0 || a.corrupt_ppm == 0 || !rng_.chance_ppm(a.corrupt_ppm)) return std::nullopt;
  ++corrupted_;
  return rng_.below(static_cast<std::uint32_t>(std::min<std::size_t>(bytes, 1u << 30)));
}

}  // namespace imc::lab
