// Particles on rings about a centre (2D): a curved free face that the particles follow. On
// the square lattice a circular hole's edge is a staircase whose corners, a spacing apart,
// the SPH equilibrium sees at every resolution; its first row reads 15 % low however fine
// the lattice (cases/reference/plate_hole/discrete_equilibrium.py solves it). On rings the
// same equations hold it within a few per cent.
//
// The layout: ring k at r = inner + (k + 1/2) dx for k < round((outer - inner) / dx), with
// m = 4 round(2 pi r / (4 dx)) particles at angles (i + 1/2) 2 pi / m, so that the layout is
// symmetric about both axes through the centre and no particle sits on them; each has the
// volume dx 2 pi r / m, so the rings' mass is the annulus'. The rings end at the edge
// inner + round((outer - inner) / dx) dx, and box bodies keep their lattice sites at r >= edge:
// cells whose centres lie beyond a circle cover its outside on average,
// so the seam neither gains nor loses mass.
#pragma once

#include <cmath>
#include <numbers>

#include "engine/particles/particle_store.hpp"
#include "engine/sim/lattice_fill.hpp"

namespace iksph {

struct Rings {
  Vec<2> centre;
  Real inner_radius = 0, outer_radius = 0;
};

inline Index ring_count(const Rings& rings, Real dx) {
  return static_cast<Index>(std::llround((rings.outer_radius - rings.inner_radius) / dx));
}

inline Real ring_radius(const Rings& rings, Index k, Real dx) {
  return rings.inner_radius + (Real(k) + Real(0.5)) * dx;
}

// A multiple of four, at least four.
inline Index particles_on_ring(Real radius, Real dx) {
  const Index quarters = std::llround(2 * std::numbers::pi * radius / (4 * dx));
  return 4 * std::max<Index>(1, quarters);
}

inline Index ring_particle_count(const Rings& rings, Real dx) {
  Index n = 0;
  for (Index k = 0; k < ring_count(rings, dx); ++k)
    n += particles_on_ring(ring_radius(rings, k, dx), dx);
  return n;
}

// Where the rings' particles end: outer_radius rounded to whole rings.
inline Real rings_edge(const Rings& rings, Real dx) {
  return rings.inner_radius + Real(ring_count(rings, dx)) * dx;
}

// Whether a box body keeps its lattice site x: outside the rings' edge.
inline bool outside_rings(const Rings& rings, const Vec<2>& x, Real dx) {
  return (x - rings.centre).norm() >= rings_edge(rings, dx);
}

inline Index fill_rings(ParticleStore<2>& store, const Rings& rings, Real dx,
                        const FillSpec<2>& spec) {
  Index added = 0;
  for (Index k = 0; k < ring_count(rings, dx); ++k) {
    const Real r = ring_radius(rings, k, dx);
    const Index m = particles_on_ring(r, dx);
    const Real step = 2 * std::numbers::pi / Real(m);
    const Real mass = spec.density * dx * r * step;
    for (Index i = 0; i < m; ++i) {
      const Real angle = (Real(i) + Real(0.5)) * step;
      const Index p = store.add_particle();
      store.real(Field::position, 0)[p] = rings.centre[0] + r * std::cos(angle);
      store.real(Field::position, 1)[p] = rings.centre[1] + r * std::sin(angle);
      store.real(Field::mass)[p] = mass;
      store.real(Field::density)[p] = spec.density;
      store.integer(Field::material)[p] = spec.material;
      store.integer(Field::role)[p] = static_cast<Index>(spec.role);
      ++added;
    }
  }
  return added;
}

}  // namespace iksph
