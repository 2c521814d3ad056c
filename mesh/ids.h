// Typed element indices of the half-edge mesh (VertexId, HalfEdgeId, FaceId) and the
// small Result type the mesh API returns instead of throwing.
// Plain values, no ownership, no threads. On the replicated path: ids are array
// indices, identical on every instance, and their order is the total order that all
// deterministic work queues sort by.
#pragma once

#include <compare>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace imc::mesh {

// One index type per element kind, so a vertex index can never be passed as a face.
// The default-constructed id is invalid (0xFFFFFFFF), which is also its wire value.
template <class Tag>
struct Id {
  static constexpr std::uint32_t kInvalid = 0xFFFFFFFFu;

  std::uint32_t idx = kInvalid;

  constexpr Id() = default;
  constexpr explicit Id(std::uint32_t i) : idx(i) {}

  [[nodiscard]] constexpr bool is_valid() const { return idx != kInvalid; }
  [[nodiscard]] constexpr std::uint32_t value() const { return idx; }
  constexpr auto operator<=>(const Id&) const = default;
};

struct VertexTag {};
struct HalfEdgeTag {};
struct FaceTag {};
using VertexId = Id<VertexTag>;
using HalfEdgeId = Id<HalfEdgeTag>;
using FaceId = Id<FaceTag>;

// Either a value or a readable error text (what was wrong and where).
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  static Result failure(std::string message) { return Result(Error{std::move(message)}); }

  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  [[nodiscard]] T& value() { return std::get<0>(v_); }
  [[nodiscard]] const T& value() const { return std::get<0>(v_); }
  [[nodiscard]] T& operator*() { return value(); }
  [[nodiscard]] const T& operator*() const { return value(); }
  [[nodiscard]] T* operator->() { return &value(); }
  [[nodiscard]] const T* operator->() const { return &value(); }
  // Empty when ok().
  [[nodiscard]] const std::string& error() const {
    static const std::string kNone;
    return ok() ? kNone : std::get<1>(v_).message;
  }

 private:
  struct Error {
    std::string message;
  };
  explicit Result(Error e) : v_(std::move(e)) {}
  std::variant<T, Error> v_;
};

}  // namespace imc::mesh
