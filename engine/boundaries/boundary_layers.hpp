// Helpers that lay the boundary the source's stress-boundary method needs around a body:
// `stress_layers` layers of stress particles, then `fixed_layers` layers of fixed particles.
//   - around a box (2D or 3D): the boxes of the two shells, slab by slab, so that they tile the
//     shells exactly on the body's lattice (square corners);
//   - around a polygon (2D): the lattice sites of a band at a distance from the polygon.
#pragma once

#include <vector>

#include "engine/core/box.hpp"
#include "engine/particles/particle_store.hpp"
#include "engine/sim/lattice_fill.hpp"

namespace iksph {

template <int D>
struct LayerBox {
  Box<D> box;
  Role role;
  int axis;  // the slab's normal
  int side;  // 0: below the body along `axis`, 1: above
};

// Slabs normal to axis d, from the last axis to the first; a slab spans the outer range of its
// shell along the axes before d and the inner range along the axes after d, which tiles each
// shell without overlap or gap. Order per axis: stress below, fixed below, stress above, fixed
// above.
template <int D>
std::vector<LayerBox<D>> layers_around_box(const Box<D>& body, Real dx, int stress_layers,
                                           int fixed_layers) {
  const Real ts = stress_layers * dx, tf_outer = (stress_layers + fixed_layers) * dx;
  std::vector<LayerBox<D>> out;
  for (int d = D - 1; d >= 0; --d)
    for (int side = 0; side < 2; ++side)
      for (int shell = 0; shell < 2; ++shell) {
        const Real inner = shell == 0 ? 0 : ts, outer = shell == 0 ? ts : tf_outer;
        if (outer == inner) continue;
        Box<D> b;
        for (int e = 0; e < D; ++e) {
          const Real grow = e < d ? outer : inner;
          b.lower[e] = body.lower[e] - grow;
          b.upper[e] = body.upper[e] + grow;
        }
        if (side == 0) {
          b.lower[d] = body.lower[d] - outer;
          b.upper[d] = body.lower[d] - inner;
        } else {
          b.lower[d] = body.upper[d] + inner;
          b.upper[d] = body.upper[d] + outer;
        }
        out.push_back({b, shell == 0 ? Role::stress_boundary : Role::fixed, d, side});
      }
  return out;
}

// Distance from x to the closed polygon's edges.
inline Real distance_to_polygon(const std::vector<Vec<2>>& polygon, const Vec<2>& x) {
  Real best = std::numeric_limits<Real>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec<2> a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    const Vec<2> ab = b - a;
    const Real t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), Real(0), Real(1));
    best = std::min(best, (x - (a + t * ab)).norm());
  }
  return best;
}

inline bool inside_polygon(const std::vector<Vec<2>>& polygon, const Vec<2>& x) {
  bool inside = false;
  for (std::size_t k = 0, l = polygon.size() - 1; k < polygon.size(); l = k++) {
    const Vec<2>& a = polygon[k];
    const Vec<2>& b = polygon[l];
    if ((a[1] > x[1]) != (b[1] > x[1]) &&
        x[0] < (b[0] - a[0]) * (x[1] - a[1]) / (b[1] - a[1]) + a[0])
      inside = !inside;
  }
  return inside;
}

// Appends the lattice sites (spacing dx, anchored at `anchor` + dx/2 like the body's own
// lattice) outside the polygon at a distance in (inner, outer]: call it once for the stress
// layers (0, n dx] and once for the fixed ones (n dx, (n + m) dx]. Returns how many.
inline Index fill_band_around_polygon(ParticleStore<2>& store, const std::vector<Vec<2>>& polygon,
                                      const Vec<2>& anchor, Real dx, Real inner, Real outer,
                                      const FillSpec<2>& spec) {
  Box<2> bounds{polygon[0], polygon[0]};
  for (const auto& v : polygon) {
    bounds.lower = bounds.lower.cwiseMin(v);
    bounds.upper = bounds.upper.cwiseMax(v);
  }
  // Grow to whole lattice cells from the anchor, then by the band.
  Box<2> region;
  for (int d = 0; d < 2; ++d) {
    region.lower[d] = anchor[d] + std::floor((bounds.lower[d] - outer - anchor[d]) / dx) * dx;
    region.upper[d] = anchor[d] + std::ceil((bounds.upper[d] + outer - anchor[d]) / dx) * dx;
  }
  return fill_box_if(store, region, dx, spec, [&](const Vec<2>& x) {
    if (inside_polygon(polygon, x)) return false;
    const Real distance = distance_to_polygon(polygon, x);
    return distance > inner && distance <= outer;
  });
}

}  // namespace iksph
