// Civil time: the session start a capture carries and the start plus a capture time,
// from which live and replayed saves are named alike (record/civil_time.h).
#include <doctest/doctest.h>

#include <string>

#include "record/civil_time.h"

using namespace imc::record;

namespace {

std::string text(const CivilTime& t) {
  return format_utc(t);
}

}  // namespace

TEST_CASE("civil time: plus capture seconds carries through days, months, leap years") {
  CHECK(text(civil_plus(kReplayStart, 0)) == "2026-01-01T00:00:00Z");
  CHECK(text(civil_plus(kReplayStart, 61999999)) == "2026-01-01T00:01:01Z");  // whole seconds only
  CHECK(text(civil_plus(*parse_utc("2026-12-31T23:59:30Z"), 45000000)) == "2027-01-01T00:00:15Z");
  CHECK(text(civil_plus(*parse_utc("2028-02-28T23:00:00Z"), 3600000000)) == "2028-02-29T00:00:00Z");
  CHECK(text(civil_plus(*parse_utc("2027-02-28T23:00:00Z"), 3600000000)) == "2027-03-01T00:00:00Z");
  CHECK(parse_utc("2026-12-12T09:30:05Z").has_value());
  CHECK_FALSE(parse_utc("2026-02-29T00:00:00Z"));  // not a leap year
  CHECK_FALSE(parse_utc("2026-04-31T00:00:00Z"));
  CHECK_FALSE(parse_utc("2026-12-12 09:30:05Z"));
  CHECK_FALSE(parse_utc("2026-12-12T24:00:00Z"));
  CHECK_FALSE(parse_utc(""));
}

TEST_CASE("civil time: a capture without a start time names its saves from the fixed replay date") {
  CaptureInfo info;
  CHECK(text(session_start_of(info)) == "2026-01-01T00:00:00Z");
  info.start_utc = "2025-06-30T12:00:00Z";
  CHECK(text(session_start_of(info)) == "2025-06-30T12:00:00Z");
  info.start_utc = "not a time";
  CHECK(text(session_start_of(info)) == "2026-01-01T00:00:00Z");
}
