// The `failure` module: the source's failure mark eta (DESIGN.md 1.6). After each step the
// materials whose model marks failure (engine/materials/failure_mark.hpp) set eta = 0 where
// the stress reaches the strength; how eta enters the pair sums is the scene's coupling.
#pragma once

#include "engine/failure/coupling.hpp"
#include "engine/modules/module_info.hpp"
#include "engine/sim/step_view.hpp"

namespace iksph {

inline constexpr Field kFailureFields[] = {Field::failure_mark, Field::failure_mode,
                                           Field::failure_step};

inline constexpr KeySpec kFailureKeys[] = {
    {.table = "physics",
     .name = "coupling",
     .kind = KeyKind::choice,
     .fallback = "\"paper\"",
     .help = "how the failure mark enters the sums (below)",
     .choices = "paper, pairwise"},
};

inline constexpr ModuleInfo kFailureModule{
    .effect = Effect::failure,
    .name = "failure",
    .help =
        "the failure mark eta of materials with model `mark` (tension cut-off, then "
        "Mohr-Coulomb)",
    .fields = kFailureFields,
    .keys = kFailureKeys,
    .phase = Phase::failure,
};

// The paper coupling's eta_i scales every rate of i alike (the source's eq. 12), so it is taken
// out of the pair sums and applied here, once per particle: a failed particle has no rate at
// all. (The velocity gradient stays unscaled: it only feeds the stress rate, which is scaled.)
struct FailureHooks {
  static constexpr Effect effect = Effect::failure;
  template <int D>
  static void rate_factor(const StepView<D>& s, Index i, Real& own) {
    if (s.coupling != Coupling::paper) return;
    own = s.eta[i];
    s.drho[i] *= own;
    if (s.denergy) s.denergy[i] *= own;
  }
};

}  // namespace iksph
