// Particles on rings about a centre (2D): a curved free face that the particles follow. On
// the square lattice a circular hole's edge is a staircase whose corners, a spacing apart,
// the SPH equilibrium sees at every resolution; its first row reads 15 % low however fine
// the lattice (cases/reference/plate_hole/discrete_equilibrium.py solves it). On rings the
// same equations hold it within a few per cent.
//
// The layout: ring k at r = inner + (k + 1/2) dx for k < round((outer - inner) / dx), with
// m = 4 round(2 pi r / (4 dx)) particles at angles (i + 1/2) 2 pi / m, so that the layout is
// symmetric about both axes through the centre and no particle sits on them; each has the
// volume dx 2 pi r / m, so that as laid the rings' mass is the annulus'. The rings end at the
// edge inner + round((outer - inner) / dx) dx, and their host keeps its lattice sites at
// r >= edge: cells whose centres lie beyond a circle cover its outside on average. The seam
// is then relaxed (relax_ring_seams, below), and its volumes follow its layout.
#pragma once

#include <cmath>
#include <map>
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

// The seam where the rings meet the lattice is an irregular layout: gaps and near pairs, where
// the kernel sums lose their zeroth-order balance and a uniform stress pushes. Relaxing it:
// the solid particles within 2 dx of the rings' edge (no ring lies at 2 dx, so no ring is
// split by round-off) whose supports are full shift down the gradient of their number density
// (Lind et al. 2012's shifting, delta x = -h^2/2 grad C, at most dx / 10 a pass and dx / 2 in
// all), the rest held: walls, fixed and stress layers, and particles at a free face, whose
// one-sided support would push them out. Then each shifted particle's volume is the lattice's
// times the lattice's kernel sum over its own, so the seam's mass follows its layout.
namespace ring_seam {

inline constexpr Real kBand = 2;            // spacings either side of the edge
inline constexpr Real kLargestShift = 0.5;  // spacings, in all
inline constexpr Real kFullSupport = 0.8;   // of the lattice's kernel sum

// The candidates near the band by their laid positions, as indices into that list, bucketed in
// square cells of `size`: a particle's partners within the support, wherever the shifts take
// the two, lie in the 3 x 3 cells about its own.
class Buckets {
 public:
  Buckets(const std::vector<Vec<2>>& laid, Real size) : size_(size) {
    for (std::size_t k = 0; k < laid.size(); ++k)
      cells_[key(laid[k])].push_back(k);
  }
  template <class Visit>
  void near(const Vec<2>& laid, Visit&& visit) const {
    const long cx = cell(laid[0]), cy = cell(laid[1]);
    for (long a = cx - 1; a <= cx + 1; ++a)
      for (long b = cy - 1; b <= cy + 1; ++b)
        if (const auto it = cells_.find(pack(a, b)); it != cells_.end())
          for (std::size_t k : it->second)
            visit(k);
  }

 private:
  long cell(Real x) const { return static_cast<long>(std::floor(x / size_)); }
  static long long pack(long a, long b) {
    return (static_cast<long long>(a) << 32) ^ (b & 0xffffffff);
  }
  long long key(const Vec<2>& x) const { return pack(cell(x[0]), cell(x[1])); }
  Real size_;
  std::map<long long, std::vector<std::size_t>> cells_;
};

}  // namespace ring_seam

inline void relax_ring_seams(ParticleStore<2>& store, const std::vector<Rings>& all_rings, Real dx,
                             Real h_ratio, int passes = 30) {
  using namespace ring_seam;
  const CubicSpline<2> kernel(h_ratio * dx);
  const Real reach = kernel.support();
  Real lattice_sum = 0;  // sum_j W_ij over a square lattice, j = i included
  const int n = static_cast<int>(std::ceil(reach / dx));
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      lattice_sum += kernel.value(dx * std::hypot(Real(a), Real(b)));
  const auto role = store.integer(Field::role);
  for (const Rings& rings : all_rings) {
    const Real edge = rings_edge(rings, dx);
    std::vector<Index> candidates;
    for (Index i = 0; i < store.size(); ++i)
      if (std::abs((store.position_of(i) - rings.centre).norm() - edge) <
          (kBand + kLargestShift) * dx + reach)
        candidates.push_back(i);
    std::vector<Vec<2>> laid;
    for (Index i : candidates)
      laid.push_back(store.position_of(i));
    const Buckets buckets(laid, reach + 2 * kLargestShift * dx);
    // The kernel sum and the number density's gradient at candidate k.
    const auto kernel_sums = [&](std::size_t k, Real& sum) {
      Vec<2> g = Vec<2>::Zero();
      sum = 0;
      const Vec<2> xi = store.position_of(candidates[k]);
      buckets.near(laid[k], [&](std::size_t kj) {
        const Vec<2> xij = xi - store.position_of(candidates[kj]);
        const Real r = xij.norm();
        if (r >= reach) return;
        sum += kernel.value(r);
        if (kj != k) g += dx * dx * kernel.gradient_factor(r) * xij;
      });
      return g;
    };
    std::vector<std::size_t> moving;  // candidates that shift
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      Real sum = 0;
      (void)kernel_sums(k, sum);
      const bool in_band = std::abs((laid[k] - rings.centre).norm() - edge) < kBand * dx;
      if (in_band && role[candidates[k]] == static_cast<Index>(Role::solid) &&
          sum >= kFullSupport * lattice_sum)
        moving.push_back(k);
    }
    std::vector<Vec<2>> shift(moving.size());
    for (int pass = 0; pass < passes; ++pass) {
      for (std::size_t m = 0; m < moving.size(); ++m) {
        const std::size_t k = moving[m];
        Real sum = 0;
        Vec<2> s = -Real(0.5) * kernel.h() * kernel.h() * kernel_sums(k, sum);
        if (s.norm() > dx / 10) s *= dx / 10 / s.norm();
        const Vec<2> now = store.position_of(candidates[k]);
        const Vec<2> to = now + s;
        const Real moved = (to - laid[k]).norm();
        shift[m] = moved > kLargestShift * dx
                       ? Vec<2>(laid[k] + (to - laid[k]) * (kLargestShift * dx / moved) - now)
                       : s;
      }
      for (std::size_t m = 0; m < moving.size(); ++m)
        for (int d = 0; d < 2; ++d)
          store.real(Field::position, d)[candidates[moving[m]]] += shift[m][d];
    }
    for (std::size_t k : moving) {
      Real sum = 0;
      (void)kernel_sums(k, sum);
      const Index i = candidates[k];
      store.real(Field::mass)[i] = store.real(Field::density)[i] * dx * dx * lattice_sum / sum;
    }
  }
}

}  // namespace iksph
