#include "protocol/net/backoff.h"

#include <algorithm>

namespace imc::protocol::net {

std::chrono::milliseconds backoff_delay(const BackoffPolicy& policy, std::uint32_t attempt) {
  const std::int64_t cap = std::max<std::int64_t>(0, policy.max.count());
  std::int64_t delay = std::clamp<std::int64_t>(policy.initial.count(), 0, cap);
  const std::int64_t factor = std::max<std::uint32_t>(1, policy.factor);
  for (std::uint32_t i = 0; i < attempt && delay < cap; ++i) {
    if (delay == 0) break;
    delay = delay > cap / factor ? cap : delay * factor;
  }
  return std::chrono::milliseconds{std::min(delay, cap)};
}

}  // namespace imc::protocol::net
