// Reconnect delays for TcpClient: exponential backoff with a cap, as a pure function
// of the attempt number so that the schedule is tested without waiting for it.
// Not on the replicated path.
#pragma once

#include <chrono>
#include <cstdint>

namespace imc::protocol::net {

struct BackoffPolicy {
  std::chrono::milliseconds initial{100};  // delay before the first retry
  std::chrono::milliseconds max{5000};     // no delay is longer than this
  std::uint32_t factor = 2;                // growth per failed attempt (>= 1)
};

// Delay before retry number `attempt` (0 = the first retry after a failure or a
// disconnect): initial * factor^attempt, capped at max, without overflow for any attempt.
std::chrono::milliseconds backoff_delay(const BackoffPolicy& policy, std::uint32_t attempt);

}  // namespace imc::protocol::net
