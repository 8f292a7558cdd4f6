// The `viscosity` module: Monaghan's artificial viscosity (DESIGN.md 1.5),
//   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij for approaching pairs, else 0,
// a pair term of the momentum and energy sums (viscous_pressure in pair_terms.hpp).
#pragma once

#include "engine/modules/module_info.hpp"

namespace iksph {

inline constexpr Field kViscosityFields[] = {Field::sound_speed};

inline constexpr KeySpec kViscosityKeys[] = {
    {.table = "physics",
     .name = "viscosity",
     .kind = KeyKind::table,
     .fallback = "{}",
     .help = "Monaghan viscosity coefficients (with the `viscosity` effect)"},
    {.table = "physics.viscosity",
     .name = "alpha",
     .kind = KeyKind::number,
     .fallback = "1.0",
     .help = "the linear (bulk) coefficient",
     .lower = at_least(0)},
    {.table = "physics.viscosity",
     .name = "beta",
     .kind = KeyKind::number,
     .fallback = "1.0",
     .help = "the quadratic (shock) coefficient",
     .lower = at_least(0)},
};

inline constexpr const KeySpec& kViscosityAlpha = kViscosityKeys[1];
inline constexpr const KeySpec& kViscosityBeta = kViscosityKeys[2];

inline constexpr ModuleInfo kViscosityModule{
    .effect = Effect::viscosity,
    .name = "viscosity",
    .help = "Monaghan artificial viscosity (alpha, beta)",
    .fields = kViscosityFields,
    .keys = kViscosityKeys,
    .phase = std::nullopt,
};

}  // namespace iksph
