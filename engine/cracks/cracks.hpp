// The `cracks` module: cuts across which no pair interacts (the source's crack plate): in 2D
// segments, in 3D planar convex polygons. The crack filter (crack_filter.hpp) tests only the
// pairs of particles near a crack.
#pragma once

#include "engine/modules/module_info.hpp"

namespace iksph {

inline constexpr KeySpec kCrackKeys[] = {
    {.table = "",
     .name = "cracks",
     .kind = KeyKind::tables,
     .fallback = "[]",
     .help = "cuts no pair interacts across"},
    {.table = "cracks",
     .name = "from",
     .kind = KeyKind::vector,
     .fallback = kOptional,
     .unit = "m",
     .help = "a 2D crack's first end",
     .default_note = "required in 2D"},
    {.table = "cracks",
     .name = "to",
     .kind = KeyKind::vector,
     .fallback = kOptional,
     .unit = "m",
     .help = "a 2D crack's other end",
     .default_note = "required in 2D"},
    {.table = "cracks",
     .name = "polygon",
     .kind = KeyKind::points,
     .fallback = kOptional,
     .unit = "m",
     .help = "a 3D crack: a planar convex polygon, its vertices in order",
     .default_note = "required in 3D"},
};

inline constexpr ModuleInfo kCracksModule{
    .effect = Effect::cracks,
    .name = "cracks",
    .help = "segments (2D) or planar convex polygons (3D) across which no pair interacts",
    .fields = {},
    .keys = kCrackKeys,
    .phase = std::nullopt,
};

}  // namespace iksph
