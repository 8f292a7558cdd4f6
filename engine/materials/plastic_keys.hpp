// The strength keys and the state the plastic models share (drucker_prager, mohr_coulomb):
// c and phi as the soil's Mohr-Coulomb parameters, which each model fits its surface to, and
// the accumulated plastic shear strain they write.
#pragma once

#include "engine/materials/model_info.hpp"

namespace iksph {

inline constexpr KeySpec kPlasticStrengthKeys[] = {
    {.table = "materials",
     .name = "cohesion",
     .kind = KeyKind::number,
     .unit = "Pa",
     .help = "c",
     .lower = at_least(0)},
    {.table = "materials",
     .name = "friction_angle",
     .kind = KeyKind::number,
     .fallback = "0.0",
     .unit = "degree",
     .help = "phi",
     .lower = at_least(0),
     .upper = below(90)},
};

inline constexpr StateComponent kPlasticShearStrain[] = {{"plastic_shear_strain", "-"}};

}  // namespace iksph
