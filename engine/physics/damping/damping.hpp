// The `damping` module: velocity damping dv/dt -= zeta v during the stages that ask for it,
// to bring a body to equilibrium (DESIGN.md 1.10). A per-particle term of the rate finish.
#pragma once

#include "engine/modules/module_info.hpp"
#include "engine/sim/step_view.hpp"

namespace iksph {

inline constexpr KeySpec kDampingKeys[] = {
    {.table = "physics",
     .name = "damping",
     .kind = KeyKind::number,
     .fallback = "0",
     .unit = "1/s",
     .help = "zeta in dv/dt -= zeta v, during stages with `damping = true`",
     .lower = at_least(0)},
};

inline constexpr const KeySpec& kDampingRate = kDampingKeys[0];

inline constexpr ModuleInfo kDampingModule{
    .effect = Effect::damping,
    .name = "damping",
    .help = "velocity damping -zeta v, for reaching equilibrium",
    .fields = {},
    .keys = kDampingKeys,
    .phase = std::nullopt,
};

// The runner switches damping on and off per stage (PhysicsParameters::damped).
struct DampingHooks {
  static constexpr Effect effect = Effect::damping;
  template <int D>
  static void body_force(const StepView<D>& s, Index i, Vec<D>& b) {
    for (int d = 0; d < D; ++d)
      b[d] -= s.damping * s.vh[d][i];
  }
};

}  // namespace iksph
