// A membership-only set of 32-bit ids (open addressing, linear probing), for the
// local passes of the tessellation: cost O(region), never O(mesh). It has no
// iteration, so its layout cannot leak into any order (DESIGN.md §4). Internal to
// mesh/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace imc::mesh {

class IdSet {
 public:
  IdSet() = default;
  explicit IdSet(std::size_t expected) { reset(expected); }
  // Empties the set and sizes it for `expected` ids (keeps the allocation when it fits).
  void reset(std::size_t expected) {
    std::size_t n = 64;
    while (n < 2 * expected + 2) n *= 2;
    slots_.assign(n, kEmpty);
    count_ = 0;
  }
  bool insert(std::uint32_t id) {
    if ((count_ + 1) * 2 > slots_.size()) grow();
    std::size_t i = probe(id);
    if (slots_[i] == id) return false;
    slots_[i] = id;
    ++count_;
    return true;
  }
  [[nodiscard]] bool contains(std::uint32_t id) const {
    if (slots_.empty()) return false;
    return slots_[probe(id)] == id;
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  [[nodiscard]] std::size_t probe(std::uint32_t id) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = (id * 0x9E3779B1u) & mask;
    while (slots_[i] != kEmpty && slots_[i] != id) i = (i + 1) & mask;
    return i;
  }
  void grow() {
    std::vector<std::uint32_t> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : old.size() * 2, kEmpty);
    count_ = 0;
    for (std::uint32_t id : old)
      if (id != kEmpty) insert(id);
  }
  std::vector<std::uint32_t> slots_;
  std::size_t count_ = 0;
};

// Map from 32-bit ids to 32-bit values, same scheme (lookups only, no iteration).
class IdMap {
 public:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFu;
  IdMap() = default;
  explicit IdMap(std::size_t expected) {
    std::size_t n = 64;
    while (n < 2 * expected + 2) n *= 2;
    slots_.assign(n, {kEmpty, 0});
  }
  // Value of id, or kAbsent.
  [[nodiscard]] std::uint32_t find(std::uint32_t id) const {
    if (slots_.empty()) return kAbsent;
    const Slot& s = slots_[probe(id)];
    return s.id == id ? s.value : kAbsent;
  }
  void set(std::uint32_t id, std::uint32_t value) {
    if ((count_ + 1) * 2 > slots_.size()) grow();
    Slot& s = slots_[probe(id)];
    if (s.id != id) {
      s.id = id;
      ++count_;
    }
    s.value = value;
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  struct Slot {
    std::uint32_t id, value;
  };
  [[nodiscard]] std::size_t probe(std::uint32_t id) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = (id * 0x9E3779B1u) & mask;
    while (slots_[i].id != kEmpty && slots_[i].id != id) i = (i + 1) & mask;
    return i;
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : old.size() * 2, {kEmpty, 0});
    count_ = 0;
    for (const Slot& s : old)
      if (s.id != kEmpty) set(s.id, s.value);
  }
  std::vector<Slot> slots_;
  std::size_t count_ = 0;
};

}  // namespace imc::mesh
