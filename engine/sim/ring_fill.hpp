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
#include <vector>

#include "engine/kernels/cubic_spline.hpp"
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

namespace iksph {

// The seam where the rings meet the lattice is an irregular layout: gaps and near pairs a
// half spacing apart, where the kernel sums lose their zeroth-order balance and a uniform
// stress pushes. Relaxing it: the particles within 1.5 dx of the rings' edge shift down the
// gradient of their number density (Lind et al. 2012's shifting, delta x = -h^2/2 grad C,
// at most dx / 10 a pass), the rest held; then each relaxed particle's volume is the
// lattice's times the lattice's kernel sum over its own, so the seam's mass follows its
// layout.
inline void relax_ring_seams(ParticleStore<2>& store, const std::vector<Rings>& all_rings, Real dx,
                             Real h_ratio, int passes = 30) {
  const CubicSpline<2> kernel(h_ratio * dx);
  const Real reach = kernel.support();
  Real lattice_sum = 0;  // sum_j W_ij over a square lattice, j = i included
  const int n = static_cast<int>(std::ceil(reach / dx));
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      lattice_sum += kernel.value(dx * std::hypot(Real(a), Real(b)));
  for (const Rings& rings : all_rings) {
    const Real edge = rings_edge(rings, dx);
    std::vector<Index> near, moving;  // candidates within reach of the band; the band
    for (Index i = 0; i < store.size(); ++i) {
      const Real off = std::abs((store.position_of(i) - rings.centre).norm() - edge);
      if (off < 1.5 * dx + reach) near.push_back(i);
      if (off < 1.5 * dx) moving.push_back(i);
    }
    const auto density_gradient = [&](Index i, Real& sum) {
      Vec<2> g = Vec<2>::Zero();
      sum = 0;
      const Vec<2> xi = store.position_of(i);
      for (Index j : near) {
        const Vec<2> xij = xi - store.position_of(j);
        const Real r = xij.norm();
        if (r >= reach) continue;
        sum += kernel.value(r);
        if (j != i) g += dx * dx * kernel.gradient_factor(r) * xij;
      }
      return g;
    };
    std::vector<Vec<2>> shift(moving.size());
    for (int pass = 0; pass < passes; ++pass) {
      for (std::size_t k = 0; k < moving.size(); ++k) {
        Real sum = 0;
        Vec<2> s = -Real(0.5) * kernel.h() * kernel.h() * density_gradient(moving[k], sum);
        if (s.norm() > dx / 10) s *= dx / 10 / s.norm();
        shift[k] = s;
      }
      for (std::size_t k = 0; k < moving.size(); ++k)
        for (int d = 0; d < 2; ++d)
          store.real(Field::position, d)[moving[k]] += shift[k][d];
    }
    for (Index i : moving) {
      Real sum = 0;
      (void)density_gradient(i, sum);
      store.real(Field::mass)[i] = store.real(Field::density)[i] * dx * dx * lattice_sum / sum;
    }
  }
}

}  // namespace iksph
