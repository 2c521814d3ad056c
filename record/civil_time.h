// Civil time (UTC) as the session files carry it: a capture's start as
// "YYYY-MM-DDTHH:MM:SSZ" (CaptureInfo::start_utc), and the start plus a capture time,
// from which the live master and every replay name a saved mesh alike, so a capture
// that saves and then loads replays to the same LOAD_MESH. Old captures (no start
// time) use kReplayStart. Pure integer arithmetic (proleptic Gregorian calendar, no
// time zones, no clock); single-threaded.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "base/error.h"
#include "record/capture.h"

namespace imc::record {

struct CivilTime {
  int year = 1970, month = 1, day = 1, hour = 0, minute = 0, second = 0;
};

inline constexpr CivilTime kReplayStart{2026, 1, 1, 0, 0, 0};

// "YYYY-MM-DDTHH:MM:SSZ" -> civil time; an error unless exactly that form ("expected
// YYYY-MM-DDTHH:MM:SSZ, got '...'") and a real date ("no such day: 2026-02-29").
[[nodiscard]] base::Result<CivilTime> parse_utc(std::string_view text);
[[nodiscard]] std::string format_utc(const CivilTime& t);
// `start` plus floor(time_us / 1e6) seconds, carried through days, months and years.
[[nodiscard]] CivilTime civil_plus(const CivilTime& start, std::uint64_t time_us);
// The start a capture's saves are named from (kReplayStart when it has none).
[[nodiscard]] CivilTime session_start_of(const CaptureInfo& info);

}  // namespace imc::record
