// Civil time arithmetic (see civil_time.h).
#include "record/civil_time.h"

#include <cstdio>

namespace imc::record {

namespace {

// Days since 1970-01-01 of a proleptic Gregorian date, and back (H. Hinnant's algorithms).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civil_from_days(std::int64_t z, int& y, int& m, int& d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2));
}

bool digits(std::string_view s, std::size_t at, std::size_t n, int& out) {
  out = 0;
  for (std::size_t i = at; i < at + n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    out = out * 10 + (s[i] - '0');
  }
  return true;
}

}  // namespace

base::Result<CivilTime> parse_utc(std::string_view s) {
  auto malformed = [&] {
    std::string got = "'";
    got.append(s).append("'");
    return base::Error{base::ErrorKind::syntax, "", {}, "", "YYYY-MM-DDTHH:MM:SSZ", got};
  };
  if (s.size() != 20 || s[4] != '-' || s[7] != '-' || s[10] != 'T' || s[13] != ':' ||
      s[16] != ':' || s[19] != 'Z') {
    return malformed();
  }
  CivilTime t;
  if (!digits(s, 0, 4, t.year) || !digits(s, 5, 2, t.month) || !digits(s, 8, 2, t.day) ||
      !digits(s, 11, 2, t.hour) || !digits(s, 14, 2, t.minute) || !digits(s, 17, 2, t.second)) {
    return malformed();
  }
  if (t.hour > 23 || t.minute > 59 || t.second > 59) {
    return base::Error{
        base::ErrorKind::bad_value, "", {}, "no such time of day: " + std::string(s.substr(11, 8))};
  }
  // The day must exist (no 31 April, 29 February only in leap years).
  bool real = t.month >= 1 && t.month <= 12 && t.day >= 1;
  if (real) {
    int y = 0, m = 0, d = 0;
    civil_from_days(
        days_from_civil(t.year, static_cast<unsigned>(t.month), static_cast<unsigned>(t.day)), y, m,
        d);
    real = y == t.year && m == t.month && d == t.day;
  }
  if (!real) {
    return base::Error{
        base::ErrorKind::bad_value, "", {}, "no such day: " + std::string(s.substr(0, 10))};
  }
  return t;
}

std::string format_utc(const CivilTime& t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02dZ", t.year, t.month, t.day, t.hour,
                t.minute, t.second);
  return buf;
}

CivilTime civil_plus(const CivilTime& start, std::uint64_t time_us) {
  const std::int64_t base = days_from_civil(start.year, static_cast<unsigned>(start.month),
                                            static_cast<unsigned>(start.day)) *
                                86400 +
                            start.hour * 3600 + start.minute * 60 + start.second;
  const std::int64_t t = base + static_cast<std::int64_t>(time_us / 1000000);
  const std::int64_t days = t >= 0 ? t / 86400 : (t - 86399) / 86400;
  const std::int64_t secs = t - days * 86400;
  CivilTime out;
  civil_from_days(days, out.year, out.month, out.day);
  out.hour = static_cast<int>(secs / 3600);
  out.minute = static_cast<int>(secs / 60 % 60);
  out.second = static_cast<int>(secs % 60);
  return out;
}

CivilTime session_start_of(const CaptureInfo& info) {
  if (auto t = parse_utc(info.start_utc)) return *t;
  return kReplayStart;
}

}  // namespace imc::record
