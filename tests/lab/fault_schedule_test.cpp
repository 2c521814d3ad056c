// The fault proxy's schedule (tests/lab/fault_schedule.h): parsing with exact errors,
// the faults in force at each time, and the seeded link model's decisions.
#include "fault_schedule.h"  // beside it

#include <doctest/doctest.h>

#include <algorithm>

using namespace imc::lab;

namespace {
Schedule parse(const char* text) {
  auto s = parse_schedule(text, "net.faults");
  REQUIRE_MESSAGE(s.ok(), (s.ok() ? "" : s.error().message()));
  return *s;
}
std::string error_of(const char* text) {
  auto s = parse_schedule(text, "net.faults");
  REQUIRE_FALSE(s.ok());
  return s.error().message();
}
}  // namespace

TEST_CASE("a schedule parses into faults with their times and arguments") {
  const Schedule s = parse(
      "# the lab's replica 3\n"
      "0 - delay 50 20\n"
      "2.5 12.5 partition   # ten seconds\n"
      "1 - loss 10\n"
      "1 - dup 0.5\n"
      "3 - rate 100mbit\n"
      "7 - reset\n"
      "4 9 stall\n");
  REQUIRE(s.faults.size() == 7);
  CHECK(s.faults[0] == Fault{FaultKind::delay, 0, kForever, 50000, 20000, 0, 0});
  CHECK(s.faults[1] == Fault{FaultKind::partition, 2500000, 12500000, 0, 0, 0, 0});
  CHECK(s.faults[2].ppm == 100000);
  CHECK(s.faults[3].ppm == 5000);
  CHECK(s.faults[4].bits_per_s == 100000000);
  CHECK(s.faults[5].kind == FaultKind::reset);
  CHECK(s.faults[6] == Fault{FaultKind::stall, 4000000, 9000000, 0, 0, 0, 0});
}

TEST_CASE("a bad schedule line is named with its line and what is wrong") {
  CHECK(error_of("0 - delay 5\n1 2 lag\n") == "net.faults:2: unknown fault 'lag'");
  CHECK(error_of("5 5 stall") == "net.faults:1: UNTIL is not after FROM");
  CHECK(error_of("0 - delay 10 20") == "net.faults:1: delay: jitter above the delay");
  CHECK(error_of("0 - loss 101") == "net.faults:1: a percentage 0..100 expected, got '101'");
  CHECK(error_of("0 - rate 5mbps") ==
        "net.faults:1: a rate like 800kbit, 100mbit or 1gbit expected, got '5mbps'");
  CHECK(error_of("x - stall") == "net.faults:1: FROM: seconds expected, got 'x'");
  CHECK(error_of("0 -") == "net.faults:1: expected FROM UNTIL KIND [ARGS]");
  CHECK(error_of("0 - corrupt") == "net.faults:1: loss, dup and corrupt take PERCENT");
  CHECK(error_of("0 - partition 3") == "net.faults:1: this fault takes no arguments");
}

TEST_CASE("faults are in force from FROM up to, not including, UNTIL") {
  const Schedule s =
      parse("1 3 partition\n2 - loss 1\n2 - loss 10\n0 - rate 1gbit\n0 - rate 100mbit\n");
  CHECK_FALSE(active_at(s, 999999).partitioned);
  CHECK(active_at(s, 1000000).partitioned);
  CHECK_FALSE(active_at(s, 3000000).partitioned);
  CHECK(active_at(s, 1999999).loss_ppm == 0);
  CHECK(active_at(s, 2000000).loss_ppm == 100000);  // the larger of the two
  CHECK(active_at(s, 0).bits_per_s == 100000000);   // the lower rate
}

TEST_CASE("stalls and partitions hold the link until the last one ends; resets come in order") {
  const Schedule s = parse("1 3 stall\n2.5 4 partition\n6 - stall\n2 - reset\n5 - reset\n");
  CHECK(released_at(s, 500000) == 500000);
  CHECK(released_at(s, 1000000) == 4000000);  // the stall runs into the partition
  CHECK(released_at(s, 4500000) == 4500000);
  CHECK(released_at(s, 6000000) == kForever);
  CHECK(next_reset_after(s, -1) == 2000000);
  CHECK(next_reset_after(s, 2000000) == 5000000);
  CHECK_FALSE(next_reset_after(s, 5000000).has_value());
}

TEST_CASE("UDP loss and duplication follow their rates and replay by seed") {
  const Schedule s = parse("0 - loss 10\n0 - dup 1\n");
  LinkModel a(s, 7), b(s, 7), c(s, 8);
  std::uint64_t sent = 0, differs = 0;
  for (int i = 0; i < 100000; ++i) {
    const auto x = a.datagram(i * 10, 100);
    CHECK(x == b.datagram(i * 10, 100));
    differs += x.size() != c.datagram(i * 10, 100).size();
    sent += x.size();
  }
  CHECK(a.lost() >= 9500);
  CHECK(a.lost() <= 10500);
  CHECK(a.duplicated() >= 800);  // 1 % of the 90 % kept
  CHECK(a.duplicated() <= 1000);
  CHECK(sent == 100000 - a.lost() + a.duplicated());
  CHECK(differs > 0);  // another seed, other datagrams
}

TEST_CASE("a partition drops datagrams and holds a stream; delay and jitter stay in range") {
  const Schedule s = parse("0 - delay 50 20\n1 2 partition\n");
  LinkModel m(s, 3);
  for (int i = 0; i < 1000; ++i) {
    const auto t = m.datagram(i * 100, 10);
    REQUIRE(t.size() == 1);
    CHECK(t[0] >= i * 100 + 30000);
    CHECK(t[0] <= i * 100 + 70000);
  }
  CHECK(m.datagram(1500000, 10).empty());
  CHECK(m.lost() == 1);
  // A stream never reorders, however the jitter falls, and a chunk in the partition
  // goes out at its end.
  LinkModel st(s, 4);
  std::int64_t last = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t due = st.stream(i * 100, 1000);
    CHECK(due >= last);
    last = due;
  }
  CHECK(st.stream(1200000, 1000) == 2000000);
}

TEST_CASE("corrupt garbles chunks at their rate, only while in force") {
  const Schedule s = parse("1 2 corrupt 50\n");
  LinkModel m(s, 9);
  int garbled = 0;
  for (int i = 0; i < 1000; ++i) CHECK_FALSE(m.corrupt_at(i, 100).has_value());
  for (int i = 0; i < 1000; ++i) {
    const auto at = m.corrupt_at(1000000 + i, 100);
    if (at) {
      ++garbled;
      CHECK(*at < 100);
    }
  }
  CHECK(garbled > 400);
  CHECK(garbled < 600);
  CHECK(m.corrupted() == static_cast<std::uint64_t>(garbled));
}

TEST_CASE("a rate serialises: 125000 bytes at 1 Mbit/s take one second") {
  const Schedule s = parse("0 - rate 1mbit\n");
  LinkModel m(s, 1);
  CHECK(m.stream(0, 62500) == 500000);
  CHECK(m.stream(0, 62500) == 1000000);
  CHECK(m.stream(3000000, 125) == 3001000);  // an idle link starts afresh
}
