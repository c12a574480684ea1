#pragma once

#include <compare>
#include <cstdint>
#include <functional>
#include <limits>
#include <ostream>

namespace tenon {

// An index that cannot be mixed with an index of another kind: a PartId is not an OperationId even
// though both are small integers. Mixing integer ids is the likeliest silent bug in this domain.
template <typename Tag>
class TypedId {
 public:
  using value_type = std::int32_t;
  static constexpr value_type kInvalid = -1;

  constexpr TypedId() = default;
  constexpr explicit TypedId(value_type value) : value_(value) {}
  constexpr explicit TypedId(std::size_t value) : value_(static_cast<value_type>(value)) {}

  [[nodiscard]] constexpr value_type value() const { return value_; }
  [[nodiscard]] constexpr std::size_t index() const { return static_cast<std::size_t>(value_); }
  [[nodiscard]] constexpr bool valid() const { return value_ >= 0; }

  constexpr auto operator<=>(const TypedId&) const = default;

  friend std::ostream& operator<<(std::ostream& out, TypedId id) { return out << id.value_; }

 private:
  value_type value_ = kInvalid;
};

using PartId = TypedId<struct PartTag>;
using AssemblyId = TypedId<struct AssemblyTag>;
using OperationId = TypedId<struct OperationTag>;
using GraspId = TypedId<struct GraspTag>;
using ObstacleId = TypedId<struct ObstacleTag>;
using VariableId = TypedId<struct VariableTag>;
using ValueId = TypedId<struct ValueTag>;
// Positions that name something as well: an input of an operation (into Operation::inputs); a
// transfer slot of the grasp CSP, which is one sequential pair (into Problem::sequential_pairs);
// one candidate transfer of a slot (into TransferSlot::candidates).
using InputIndex = TypedId<struct InputTag>;
using SlotIndex = TypedId<struct SlotTag>;
using CandidateIndex = TypedId<struct CandidateTag>;

}  // namespace tenon

template <typename Tag>
struct std::hash<tenon::TypedId<Tag>> {
  std::size_t operator()(tenon::TypedId<Tag> id) const noexcept {
    return std::hash<std::int32_t>{}(id.value());
  }
};
