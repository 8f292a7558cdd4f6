// The `excavation` module: the killing particle method (DESIGN.md 1.7). Each [[excavation]]
// part groups the particles near its search points at set-up (killing.hpp); a stage's
// `excavate` removes them from the simulation at its start.
#pragma once

#include "engine/modules/module_info.hpp"

namespace iksph {

inline constexpr Field kExcavationFields[] = {Field::excavation_part};

inline constexpr KeySpec kExcavationKeys[] = {
    {.table = "",
     .name = "excavation",
     .kind = KeyKind::tables,
     .fallback = "[]",
     .help = "the parts the stages remove"},
    {.table = "excavation",
     .name = "name",
     .kind = KeyKind::string,
     .help = "referred to by "
             "stages"},
    {.table = "excavation",
     .name = "polygon",
     .kind = KeyKind::points,
     .fallback = kOptional,
     .unit = "m",
     .help = "`[[x, y], ...]`, at least 3 vertices in order, inside the domain",
     .default_note = "required in 2D"},
    {.table = "excavation",
     .name = "box",
     .kind = KeyKind::box,
     .fallback = kOptional,
     .unit = "m",
     .help = "inside the domain",
     .default_note = "required in 3D"},
    {.table = "",
     .name = "excavation_search",
     .kind = KeyKind::table,
     .fallback = "{}",
     .help = "the search points that group particles into parts"},
    {.table = "excavation_search",
     .name = "spacing",
     .kind = KeyKind::number,
     .fallback = "0.5",
     .unit = "dx",
     .help = "search points' spacing",
     .lower = above(0),
     .upper = at_most(1)},
    {.table = "excavation_search",
     .name = "radius",
     .kind = KeyKind::number,
     .fallback = "0.5",
     .unit = "dx",
     .help = "a particle closer than this to a search point joins the part",
     .lower = above(0),
     .upper = at_most(1)},
};

inline constexpr ModuleInfo kExcavationModule{
    .effect = Effect::excavation,
    .name = "excavation",
    .help = "killing-particle excavation of scheduled parts",
    .fields = kExcavationFields,
    .keys = kExcavationKeys,
    .phase = std::nullopt,
};

}  // namespace iksph
