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
  CHECK(parse_utc("2026-12-12T09:30:05Z").ok());
}

TEST_CASE("civil time: a malformed start or one that is no real date is named in the error") {
  auto error = [](const char* text) { return parse_utc(text).error().message(); };
  CHECK(error("2026-02-29T00:00:00Z") == "no such day: 2026-02-29");  // not a leap year
  CHECK(error("2026-04-31T00:00:00Z") == "no such day: 2026-04-31");
  CHECK(error("2026-13-01T00:00:00Z") == "no such day: 2026-13-01");
  CHECK(error("0000-00-00T00:00:00Z") == "no such day: 0000-00-00");
  CHECK(error("2026-12-12T24:00:00Z") == "no such time of day: 24:00:00");
  CHECK(error("2026-12-12 09:30:05Z") ==
        "expected YYYY-MM-DDTHH:MM:SSZ, got '2026-12-12 09:30:05Z'");
  CHECK(error("2026-12-1xT09:30:05Z") ==
        "expected YYYY-MM-DDTHH:MM:SSZ, got '2026-12-1xT09:30:05Z'");
  CHECK(error("") == "expected YYYY-MM-DDTHH:MM:SSZ, got ''");
}

TEST_CASE("civil time: a capture without a start time names its saves from the fixed replay date") {
  CaptureInfo info;
  CHECK(text(session_start_of(info)) == "2026-01-01T00:00:00Z");
  info.start_utc = "2025-06-30T12:00:00Z";
  CHECK(text(session_start_of(info)) == "2025-06-30T12:00:00Z");
  info.start_utc = "not a time";
  CHECK(text(session_start_of(info)) == "2026-01-01T00:00:00Z");
}
