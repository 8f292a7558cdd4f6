// The `failure` module: the source's failure mark eta (DESIGN.md 1.6). After each step the
// materials whose model marks failure (engine/materials/failure_mark.hpp) set eta = 0 where
// the stress reaches the strength; how eta enters the pair sums is the scene's coupling.
#pragma once

#include "engine/modules/module_info.hpp"

namespace iksph {

// How the failure mark enters the sums (DESIGN.md 1.6): `paper` G_ij = eta_i g_ij, applied
// per particle after the sums; `pairwise` G_ij = eta_i eta_j g_ij, per pair; `none` without
// the failure module.
enum class Coupling { none, paper, pairwise };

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

}  // namespace iksph
