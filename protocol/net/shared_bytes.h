// The unit the transport moves: an immutable, reference-counted byte buffer, so that
// one encoded frame is queued to every session without a copy. Immutable once made,
// so sharing across threads is safe. Not on the replicated path.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace imc::protocol::net {

using SharedBytes = std::shared_ptr<const std::vector<std::uint8_t>>;

inline SharedBytes make_shared_bytes(std::vector<std::uint8_t> bytes) {
  return std::make_shared<const std::vector<std::uint8_t>>(std::move(bytes));
}

inline SharedBytes make_shared_bytes(std::string_view text) {
  return std::make_shared<const std::vector<std::uint8_t>>(text.begin(), text.end());
}

inline std::string_view as_text(std::span<const std::uint8_t> bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

}  // namespace imc::protocol::net
