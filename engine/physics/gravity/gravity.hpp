// The `gravity` module: a body force g on every particle that moves (DESIGN.md 1.3, b).
// Its term is added per particle after the pair sums (Simulation's rate finish).
#pragma once

#include "engine/modules/module_info.hpp"
#include "engine/sim/step_view.hpp"

namespace iksph {

inline constexpr KeySpec kGravityKeys[] = {
    {.table = "physics",
     .name = "gravity",
     .kind = KeyKind::vector,
     .fallback = "0",
     .unit = "m/s^2",
     .help = "body force g (with the `gravity` effect); the last axis is up"},
};

inline constexpr ModuleInfo kGravityModule{
    .effect = Effect::gravity,
    .name = "gravity",
    .help = "body force g on every moving particle",
    .fields = {},
    .keys = kGravityKeys,
    .phase = std::nullopt,
};

struct GravityHooks {
  static constexpr Effect effect = Effect::gravity;
  template <int D>
  static void body_force(const StepView<D>& s, Index, Vec<D>& b) {
    b += s.gravity;
  }
};

}  // namespace iksph
