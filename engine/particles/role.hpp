// What a particle is to the step: a deformable solid, a retaining wall, a stress-boundary
// particle or a fixed virtual particle (DESIGN.md 1.8). Stored per particle (Field::role).
#pragma once

#include "engine/core/types.hpp"

namespace iksph {

enum class Role : Index {
  solid = 0,            // soil or any deformable body
  wall = 1,             // a retaining wall: a solid of its own material, labelled for output
  stress_boundary = 2,  // integrated like a solid, stress reset to a prescribed state
  fixed = 3,            // type I virtual particle: position and velocity fixed
};

constexpr Index role_of(Role r) {
  return static_cast<Index>(r);
}

constexpr const char* role_name(Role role) {
  switch (role) {
    case Role::solid:
      return "solid";
    case Role::wall:
      return "wall";
    case Role::stress_boundary:
      return "stress_boundary";
    case Role::fixed:
      return "fixed";
  }
  return "unknown";
}

}  // namespace iksph
