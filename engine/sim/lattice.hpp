// How the bodies' particles are laid (lattice_fill.hpp fills them): each box on its own
// lattice from its lower corner (the source's), or every box on one lattice anchored at the
// origin, whose sites a box takes where they lie within it.
#pragma once

#include <cmath>

#include "engine/core/types.hpp"

namespace iksph {

enum class Lattice { bodies, shared };

// The index m of the shared lattice's first site (m + 1/2) dx at or above x; a site within
// 1e-9 dx of x counts as at it, so that a box edge on a site gives the site to the box above.
inline Index first_shared_site(Real x, Real dx) {
  return static_cast<Index>(std::ceil(x / dx - Real(0.5) - Real(1e-9)));
}

}  // namespace iksph
