// The `hourglass` module: control of SPH's zero-energy (odd-even) mode, after Ganzenmüller's
// hourglass control for total-Lagrangian SPH (2015), written for the engine's updated-Lagrangian
// sums. The mode is invisible to the stress: an odd-even velocity field has no SPH velocity
// gradient, so nothing resists it, and under compression the lattice's own error makes it grow
// (issue #17: the pit's soil column from ~5 s on). The control gives the mode the stiffness it
// lacks, and nothing else:
//   1. a pass sums, per particle, the kernel moment M_i = -sum_j V_j x_ij (x) g_ij and the
//      reference's N_i = -sum_j V_j X_ij (x) g_ij (X: the positions the run started from), and
//      keeps F_i = M_i N_i^-1: the corrected-gradient deformation gradient, exact for every
//      affine map X -> x, truncated supports included;
//   2. a pass gives each pair its mismatch eps_ij = x_ij - (F_i + F_j)/2 X_ij (zero for any
//      affine motion, rigid rotations included), its normal part delta_ij = eps_ij . x_ij / r,
//      and the central pair force
//        m_i a_i = -m_j a_j = -alpha E V_i V_j w_ij delta_ij / |X_ij|^2 x_ij / r,
//      E the material's Young's modulus, w_ij = r |dW/dr| (Ganzenmüller weighs by W). It is
//      central and equal and opposite: linear and angular momentum are kept.
// Both passes take pairs of one material only: across an interface between materials of
// different stiffness the strain jumps, so the motion is not affine there and a fit across it
// would resist a true kink. A particle whose own material leaves it too thin a support (a
// wall two particles thick) gets no control.
// For the odd-even mode it is a spring of stiffness ~ alpha E. Inside a body eps_ij of a smooth
// field is third order in r, a small higher-gradient term; at a free face the fitted F is only
// first order, so a thin member in bending stiffens with alpha (cases/README.md, "Hourglass
// control", has the cantilever's figures).
// Failed particles (eta = 0), particles that have yielded (a plastic model's accumulated
// plastic shear strain above zero) and supports too depleted to invert take no part: a shear
// band is not affine at the particle scale, and a spring against it would be strength the
// soil does not have (Griffiths & Lane's slope stood at F = 2 with it, against 1.38). The
// reference is the start of the run, so this is for the moderate deformations of soil that is
// elastic where the control acts.
#pragma once

#include <array>
#include <cmath>

#include "engine/core/tensor.hpp"
#include "engine/kernels/cubic_spline.hpp"
#include "engine/modules/module_info.hpp"
#include "engine/neighbours/pair_functor.hpp"

namespace iksph {

// Both passes are batched, accumulating pair functors (pair_functor.hpp): the traversal works
// out the kernel's r and gradient factor in vector lanes, and particle i's share stays in
// registers while its partners are taken.

// Pass 1: the two moments of each particle's support, in the current and the start positions.
template <int D>
struct HourglassMomentPair {
  static constexpr int NS = symmetric_components<D>;
  CubicSpline<D> kernel;
  std::array<Real* __restrict, NS> current{};   // M_i, symmetric
  std::array<Real* __restrict, D * D> start{};  // N_i, row-major
  std::array<const Real* __restrict, D> x0{};   // start positions
  const Real* __restrict volume = nullptr;      // m / rho at mid-step
  const Real* __restrict member = nullptr;      // 1: takes part, 0: failed or yielded
  const Index* __restrict material = nullptr;

  struct Own {
    Real current[NS], start[D * D], x0[D], volume;
    Index material;
    bool intact;
  };
  Own own(Index i) const {
    Own o{};
    for (int p = 0; p < D; ++p)
      o.x0[p] = x0[p][i];
    o.volume = volume[i];
    o.material = material[i];
    o.intact = member[i] != 0;
    return o;
  }
  void flush(const Own& o, Index i) const {
    for (int k = 0; k < NS; ++k)
      current[k][i] += o.current[k];
    for (int k = 0; k < D * D; ++k)
      start[k][i] += o.start[k];
  }
  void prepare(PairBatch<D>& b) const {
    kernel.from_squared(b.r2.data(), b.r.data(), b.gradient_factor.data(), b.size);
  }
  void operator()(Own& o, Index, const BatchedPair<D>& pair) const {
    const Index j = pair.j;
    if (pair.r2 == 0 || !o.intact || member[j] == 0 || material[j] != o.material) return;
    const Real f = pair.gradient_factor, vi = volume[j] * f, vj = o.volume * f;
    Real x0ij[D];
    for (int p = 0; p < D; ++p)
      x0ij[p] = o.x0[p] - x0[p][j];
    // a_ij (x) g_ij = f a_ij x_ij^T, the same seen from j (both vectors change sign).
    for (int p = 0; p < D; ++p) {
      for (int q = p; q < D; ++q) {
        const Real xx = pair.xij[p] * pair.xij[q];
        o.current[sym_index<D>(p, q)] -= vi * xx;
        current[sym_index<D>(p, q)][j] -= vj * xx;
      }
      for (int q = 0; q < D; ++q) {
        const Real xx = x0ij[p] * pair.xij[q];
        o.start[p * D + q] -= vi * xx;
        start[p * D + q][j] -= vj * xx;
      }
    }
  }
};

// F_i = M_i N_i^-1 into `start`'s storage; false where the support is too depleted to trust
// (det M below the threshold that gradient_correction uses) or the map is degenerate.
template <int D>
bool hourglass_deformation(const std::array<Real*, symmetric_components<D>>& current,
                           const std::array<Real*, D * D>& start, Index i) {
  Mat<D> m, n;
  for (int p = 0; p < D; ++p)
    for (int q = 0; q < D; ++q) {
      m(p, q) = current[sym_index<D>(p, q)][i];
      n(p, q) = start[p * D + q][i];
    }
  const Real det_n = n.determinant();
  const bool usable = m.determinant() >= Real(1e-2) && std::isfinite(det_n) && det_n > 0;
  const Mat<D> f = usable ? Mat<D>(m * n.inverse()) : Mat<D>(Mat<D>::Identity());
  for (int p = 0; p < D; ++p)
    for (int q = 0; q < D; ++q)
      start[p * D + q][i] = f(p, q);
  return usable;
}

// Pass 2: the pair forces, added to the accelerations of the pair sums. The pair's weight is
// r |dW/dr| = -f r^2 rather than Ganzenmüller's W: it peaks at the nearest neighbours, where
// the mode lives, and comes with the traversal's gradient factor f, so that
//   m_i a_i = -alpha E V_i V_j (-f) (eps_ij . x_ij) / |X_ij|^2 x_ij.
template <int D>
struct HourglassForcePair {
  CubicSpline<D> kernel;
  std::array<const Real* __restrict, D * D> deformation{};  // F_i, row-major
  std::array<const Real* __restrict, D> x0{};
  std::array<Real* __restrict, D> acceleration{};
  const Real* __restrict mass = nullptr;
  const Real* __restrict rho = nullptr;        // mid-step density
  const Real* __restrict stiffness = nullptr;  // alpha E_i, 0 where the particle takes no part
  const Index* __restrict material = nullptr;

  struct Own {
    Real deformation[D * D], x0[D], acceleration[D], mass, rho, stiffness;
    Index material;
  };
  Own own(Index i) const {
    Own o{};
    for (int k = 0; k < D * D; ++k)
      o.deformation[k] = deformation[k][i];
    for (int p = 0; p < D; ++p)
      o.x0[p] = x0[p][i];
    o.mass = mass[i];
    o.rho = rho[i];
    o.stiffness = stiffness[i];
    o.material = material[i];
    return o;
  }
  void flush(const Own& o, Index i) const {
    for (int p = 0; p < D; ++p)
      acceleration[p][i] += o.acceleration[p];
  }
  void prepare(PairBatch<D>& b) const {
    kernel.from_squared(b.r2.data(), b.r.data(), b.gradient_factor.data(), b.size);
  }
  void operator()(Own& o, Index, const BatchedPair<D>& pair) const {
    const Index j = pair.j;
    if (pair.r2 == 0 || o.stiffness == 0 || stiffness[j] == 0 || material[j] != o.material) return;
    Real x0ij[D], r02 = 0;
    for (int p = 0; p < D; ++p) {
      x0ij[p] = o.x0[p] - x0[p][j];
      r02 += x0ij[p] * x0ij[p];
    }
    Real normal = 0;  // eps_ij . x_ij
    for (int p = 0; p < D; ++p) {
      Real predicted = 0;
      for (int q = 0; q < D; ++q)
        predicted += (o.deformation[p * D + q] + deformation[p * D + q][j]) * x0ij[q];
      normal += (pair.xij[p] - Real(0.5) * predicted) * pair.xij[p];
    }
    // times m_j for i and -m_i for j; both share 1 / (rho_i rho_j).
    const Real spring = -o.stiffness * pair.gradient_factor * normal / (r02 * o.rho * rho[j]);
    for (int p = 0; p < D; ++p) {
      o.acceleration[p] -= mass[j] * spring * pair.xij[p];
      acceleration[p][j] += o.mass * spring * pair.xij[p];
    }
  }
};

inline constexpr Field kHourglassFields[] = {Field::hourglass_deformation};

inline constexpr KeySpec kHourglassKeys[] = {
    {.table = "physics",
     .name = "hourglass",
     .kind = KeyKind::table,
     .fallback = "{}",
     .help = "zero-energy-mode control (with the `hourglass` effect)"},
    {.table = "physics.hourglass",
     .name = "stiffness",
     .kind = KeyKind::number,
     .fallback = "1.0",
     .help = "alpha: the odd-even mode's spring, as a fraction of the Young's modulus",
     .lower = above(0),
     .upper = at_most(100)},
};

inline constexpr const KeySpec& kHourglassStiffness = kHourglassKeys[1];

inline constexpr ModuleInfo kHourglassModule{
    .effect = Effect::hourglass,
    .name = "hourglass",
    .help =
        "zero-energy (odd-even) mode control: a spring on each pair's departure from the "
        "local affine motion (Ganzenmüller 2015)",
    .fields = kHourglassFields,
    .keys = kHourglassKeys,
    .phase = Phase::hourglass,
};

}  // namespace iksph
