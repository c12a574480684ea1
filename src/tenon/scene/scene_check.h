#pragma once

#include <string>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/scene/problem.h"

namespace tenon::scene {

// Bodies may touch, and may overlap by FCL's numerical noise, but not by more than this (m).
inline constexpr double kPenetrationTolerance = 1e-3;

// Two bodies of one operation that interpenetrate deeper than kPenetrationTolerance: a scene that
// cannot exist.
struct ScenePenetration {
  std::string operation;
  std::string body_a;    // "part 'leg1'"
  std::string body_b;    // "obstacle 'stand'", "the floor" or "part 'seat'"
  double depth = 0.0;    // m
  SourceLocation where;  // the operation's

  [[nodiscard]] std::string message() const;
};

// For every operation, each of its parts at its world pose against every obstacle, the floor and
// the operation's other parts (of other inputs and of its own input assembly). For a pick that is
// the part where it lies.
std::vector<ScenePenetration> scene_penetrations(const Problem& problem);

// Throws InputError at the operation of the first penetration found.
void check_scene(const Problem& problem);

}  // namespace tenon::scene
