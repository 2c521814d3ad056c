// The fault proxy's schedule (tests/lab/fault_proxy_main.cpp, issue 16): which faults a
// link has at each moment, and, seeded, what becomes of each datagram and each chunk
// of a TCP stream. Pure: times are microseconds since the proxy started, given by the
// caller, so the unit tests (tests/lab/fault_schedule_test.cpp) replay it exactly.
//
// A schedule is text, one fault per line (`#` starts a comment):
//   FROM UNTIL KIND [ARGS]     FROM, UNTIL: seconds ("2", "0.5"); UNTIL "-": forever
//   delay MS [JITTER_MS]       every datagram / chunk MS later, +- JITTER_MS (uniform)
//   loss PERCENT               datagrams dropped (UDP)
//   dup PERCENT                datagrams sent twice (UDP)
//   stall                      nothing goes out until UNTIL; held, not dropped
//   partition                  UDP: dropped; TCP: held until UNTIL (TCP would retransmit)
//   reset                      at FROM, every TCP connection is closed by RST (UNTIL: -)
//   rate RATE                  the link's bandwidth: 800kbit, 100mbit, 1gbit (bits/s)
//   corrupt PERCENT            TCP chunks with one byte overwritten by 0x01 (garbage)
// Faults of one kind that overlap: the larger delay, loss and dup, the lower rate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "base/rng.h"

namespace imc::lab {

inline constexpr std::int64_t kForever = std::numeric_limits<std::int64_t>::max();

enum class FaultKind : std::uint8_t {
  delay,
  loss,
  duplicate,
  stall,
  partition,
  reset,
  rate,
  corrupt
};

struct Fault {
  FaultKind kind = FaultKind::delay;
  std::int64_t from_us = 0;
  std::int64_t until_us = kForever;
  std::int64_t delay_us = 0;
  std::int64_t jitter_us = 0;
  std::uint32_t ppm = 0;         // loss, dup: parts per million
  std::uint64_t bits_per_s = 0;  // rate
  bool operator==(const Fault&) const = default;
};

struct Schedule {
  std::vector<Fault> faults;
};

// Parses a schedule; `name` is the error's context ("net.faults" -> "net.faults:3: ...").
base::Result<Schedule> parse_schedule(std::string_view text, const std::string& name);

// The faults in force at t.
struct Active {
  std::int64_t delay_us = 0;
  std::int64_t jitter_us = 0;
  std::uint32_t loss_ppm = 0;
  std::uint32_t dup_ppm = 0;
  std::uint32_t corrupt_ppm = 0;
  bool stalled = false;
  bool partitioned = false;
  std::uint64_t bits_per_s = 0;  // 0: unlimited
};
Active active_at(const Schedule& s, std::int64_t t_us);

// The first time >= t at which no stall or partition holds the link (t itself if none).
std::int64_t released_at(const Schedule& s, std::int64_t t_us);

// The first reset strictly after `after_us`; nullopt when none is left.
std::optional<std::int64_t> next_reset_after(const Schedule& s, std::int64_t after_us);

// One direction of one link, seeded: what becomes of what enters it.
class LinkModel {
 public:
  LinkModel(const Schedule& s, std::uint64_t seed) : s_(&s), rng_(seed) {}

  // A datagram of `bytes` entering at t: the times its copies go out (in no particular
  // order; two copies with dup); empty: lost (loss, or a partition at t).
  std::vector<std::int64_t> datagram(std::int64_t t_us, std::size_t bytes);
  // A chunk of a TCP stream entering at t: when it goes out. Never before the previous
  // chunk's time (a stream stays in order), held through stalls and partitions.
  std::int64_t stream(std::int64_t t_us, std::size_t bytes);
  // Whether a chunk entering at t is garbled (corrupt), and at which of its `bytes`.
  std::optional<std::size_t> corrupt_at(std::int64_t t_us, std::size_t bytes);

  std::uint64_t lost() const { return lost_; }
  std::uint64_t duplicated() const { return duplicated_; }
  std::uint64_t corrupted() const { return corrupted_; }

 private:
  std::int64_t delayed(std::int64_t t_us, const Active& a);
  std::int64_t serialised(std::int64_t due_us, std::size_t bytes, const Active& a);

  const Schedule* s_;
  base::Rng rng_;
  std::int64_t last_stream_us_ = 0;
  std::int64_t link_free_us_ = 0;  // the rate's serialisation: when the link is free again
  std::uint64_t lost_ = 0;
  std::uint64_t duplicated_ = 0;
  std::uint64_t corrupted_ = 0;
};

}  // namespace imc::lab
