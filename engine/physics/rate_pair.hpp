// The pair terms of the IKSPH rates (DESIGN.md 1.3, 1.5; the source's eq. 5 and 11-12):
//   continuity  drho_i = sum_j m_j v_ij . G_ij
//   momentum    dv_i   = sum_j m_j (S_i + S_j - Pi_ij I + (R_i + R_j) f_ij^n) G_ij
//   energy      de_i   = -1/2 sum_j m_j (S_i + S_j - Pi_ij I + ...) : (v_ij (x) G_ij)
//   vel. grad.  L_i^ab = -sum_j (m_j / rho_j) v_ij^a G_ij^b,       S = sigma / rho^2
// with G_ij = eta_i g_ij ("paper", applied per particle after the sums: it scales all of i's
// rates alike) or eta_i eta_j g_ij ("pairwise", per pair), g_ij = grad_i W_ij.
// Each pair is evaluated once and written to both particles (g_ji = -g_ij, v_ji = -v_ij).
// Every optional term is a template flag, so an effect that is off costs no instruction.
#pragma once

#include <algorithm>
#include <array>

#include "engine/core/tensor.hpp"
#include "engine/kernels/cubic_spline.hpp"
#include "engine/modules/registry.hpp"
#include "engine/neighbours/pair_functor.hpp"

namespace iksph {

template <bool Viscosity, bool ArtificialStress, bool Energy, Coupling Eta, bool Correction>
struct PairTerms {
  static constexpr bool viscosity = Viscosity;
  static constexpr bool artificial_stress = ArtificialStress;
  static constexpr bool energy = Energy;
  static constexpr Coupling coupling = Eta;
  static constexpr bool gradient_correction = Correction;
};

template <int D>
struct RatePairData {
  static constexpr int NS = symmetric_components<D>;
  // inputs: the predicted mid-step state
  std::array<const Real* __restrict, D> v{};
  const Real* __restrict rho = nullptr;
  const Real* __restrict mass = nullptr;
  const Real* __restrict volume = nullptr;  // m / rho at mid-step, per particle
  std::array<const Real* __restrict, NS> specific_stress{};
  const Real* __restrict sound_speed = nullptr;
  std::array<const Real* __restrict, NS> artificial_stress{};
  const Real* __restrict eta = nullptr;
  // outputs
  Real* __restrict drho = nullptr;
  std::array<Real* __restrict, D> acceleration{};
  std::array<Real* __restrict, D * D> velocity_gradient{};
  Real* __restrict denergy = nullptr;
  std::array<const Real* __restrict, NS> inverse_moment{};  // gradient_correction only
  // constants
  Real h = 0;
  Real alpha = 0, beta = 0;
  Real inv_w_dx = 0;  // 1 / W(dx), for f_ij = W(r) / W(dx)
  int stress_exponent = 4;
};

template <int D, class Terms>
struct RatePair {
  static constexpr int NS = symmetric_components<D>;
  RatePairData<D> d;
  CubicSpline<D> kernel;

  // Particle i's inputs, read once for all its pairs, and its sums, kept out of memory until
  // flush.
  struct Own {
    Real v[D];
    Real specific_stress[NS], artificial_stress[NS];
    Real rho, mass, volume, sound_speed, eta;
    Real drho = 0, denergy = 0;
    Real acceleration[D] = {};
    Real velocity_gradient[D * D] = {};
  };

  Own own(Index i) const {
    Own o;
    for (int k = 0; k < D; ++k)
      o.v[k] = d.v[k][i];
    for (int k = 0; k < NS; ++k)
      o.specific_stress[k] = d.specific_stress[k][i];
    for (int k = 0; k < NS; ++k)
      o.artificial_stress[k] = Terms::artificial_stress ? d.artificial_stress[k][i] : 0;
    o.rho = d.rho[i];
    o.mass = d.mass[i];
    o.volume = d.volume[i];
    o.sound_speed = Terms::viscosity ? d.sound_speed[i] : 0;
    o.eta = Terms::coupling == Coupling::pairwise ? d.eta[i] : 1;
    return o;
  }

  void flush(const Own& o, Index i) const {
    d.drho[i] += o.drho;
    for (int k = 0; k < D; ++k)
      d.acceleration[k][i] += o.acceleration[k];
    if constexpr (Terms::energy) d.denergy[i] += o.denergy;
    for (int k = 0; k < D * D; ++k)
      d.velocity_gradient[k][i] += o.velocity_gradient[k];
  }

  // The kernel's square roots and divisions for a batch of pairs at once (pair_functor.hpp).
  void prepare(PairBatch<D>& b) const {
    kernel.from_squared(b.r2.data(), b.r.data(), b.gradient_factor.data(), b.size);
  }

  void operator()(Own& o, Index i, const BatchedPair<D>& p) const {
    if (p.r2 == 0) return;  // coincident particles: no direction, no gradient
    const Index j = p.j;
    const Vec<D>& xij = p.xij;
    const Real r2 = p.r2, r = p.r;
    const Vec<D> g = xij * p.gradient_factor;
    // Each term is computed once, unscaled, and the two sides take it with their factor: 1, or
    // eta_i eta_j under the pairwise coupling. The paper coupling's eta_i scales every rate of
    // i alike, so it is applied once per particle after the sums (Simulation::rate_finisher).
    Real eta_i = 1, eta_j = 1;
    if constexpr (Terms::coupling == Coupling::pairwise) eta_i = eta_j = o.eta * d.eta[j];
    // The velocity gradient takes the plain g (corrected per particle afterwards); the
    // conservative sums take the corrected, still antisymmetric, g~ when the effect is on.
    const Vec<D> gc = corrected(i, j, g);
    Vec<D> vij;
    for (int k = 0; k < D; ++k)
      vij[k] = o.v[k] - d.v[k][j];
    const Real side_i = d.mass[j] * eta_i, side_j = o.mass * eta_j;

    const Real divergence = vij.dot(gc);
    o.drho += side_i * divergence;
    d.drho[j] += side_j * divergence;

    const Mat<D> a = pair_tensor(o, j, xij, vij, r2, r);
    const Vec<D> ag = times(a, gc);
    for (int k = 0; k < D; ++k) {
      o.acceleration[k] += side_i * ag[k];
      d.acceleration[k][j] -= side_j * ag[k];
    }
    if constexpr (Terms::energy) {
      const Real work = Real(0.5) * vij.dot(ag);
      o.denergy -= side_i * work;
      d.denergy[j] -= side_j * work;
    }
    const Real volume_i = d.volume[j] * eta_i, volume_j = o.volume * eta_j;
    for (int p = 0; p < D; ++p)
      for (int q = 0; q < D; ++q) {
        const Real outer = vij[p] * g[q];
        o.velocity_gradient[p * D + q] -= volume_i * outer;
        d.velocity_gradient[p * D + q][j] -= volume_j * outer;
      }
  }

  // a g as scalar sums: Eigen's packet product loads a's columns as vectors right after a was
  // built element by element, and that store-to-load forwarding stalls (perf/RESULTS.md).
  static Vec<D> times(const Mat<D>& a, const Vec<D>& g) {
    Vec<D> out;
    for (int p = 0; p < D; ++p) {
      Real sum = 0;
      for (int q = 0; q < D; ++q)
        sum += a(p, q) * g[q];
      out[p] = sum;
    }
    return out;
  }

  Mat<D> pair_tensor(const Own& o, Index j, const Vec<D>& xij, const Vec<D>& vij, Real r2,
                     Real r) const {
    Mat<D> a;
    for (int p = 0; p < D; ++p)
      for (int q = p; q < D; ++q) {
        const int k = sym_index<D>(p, q);
        a(p, q) = a(q, p) = o.specific_stress[k] + d.specific_stress[k][j];
      }
    if constexpr (Terms::viscosity) {
      // Only approaching pairs are damped: mu = 0 for the others. Without a branch: once a body
      // moves, the sign of v_ij . x_ij no longer follows the lattice and a branch on it
      // mispredicts (perf/RESULTS.md).
      const Real vx = std::min(vij.dot(xij), Real(0));
      // mu = h vx / (r2 + 0.01 h^2) and the division by the mean density share one
      // reciprocal: divisions are much of a pair's cost.
      const Real spread = r2 + Real(0.01) * d.h * d.h;
      const Real rho = Real(0.5) * (o.rho + d.rho[j]);
      const Real inverse = 1 / (spread * rho);
      const Real mu = d.h * vx * rho * inverse;
      const Real c = Real(0.5) * (o.sound_speed + d.sound_speed[j]);
      a.diagonal().array() -= (-d.alpha * c * mu + d.beta * mu * mu) * (spread * inverse);
    }
    if constexpr (Terms::artificial_stress) {
      Real f = kernel.value(r) * d.inv_w_dx;
      Real fn = 1;
      for (int k = 0; k < d.stress_exponent; ++k)
        fn *= f;
      for (int p = 0; p < D; ++p)
        for (int q = p; q < D; ++q) {
          const int k = sym_index<D>(p, q);
          const Real rk = fn * (o.artificial_stress[k] + d.artificial_stress[k][j]);
          a(p, q) += rk;
          if (p != q) a(q, p) += rk;
        }
    }
    return a;
  }

  Vec<D> corrected(Index i, Index j, const Vec<D>& g) const {
    if constexpr (Terms::gradient_correction) {
      Mat<D> m;
      for (int p = 0; p < D; ++p)
        for (int q = p; q < D; ++q) {
          const int k = sym_index<D>(p, q);
          m(p, q) = m(q, p) = Real(0.5) * (d.inverse_moment[k][i] + d.inverse_moment[k][j]);
        }
      return m * g;
    } else {
      (void)i, (void)j;
      return g;
    }
  }
};

// Calls fn.template operator()<Terms>() with the flags the effects ask for: the one runtime
// branch of a step, taken once before the pair loop.
template <class Fn>
void with_pair_terms(bool viscosity, bool artificial_stress, bool energy, Coupling coupling,
                     bool correction, Fn&& fn) {
  auto by_correction = [&]<bool V, bool A, bool E, Coupling C>() {
    correction ? fn.template operator()<PairTerms<V, A, E, C, true>>()
               : fn.template operator()<PairTerms<V, A, E, C, false>>();
  };
  auto by_coupling = [&]<bool V, bool A, bool E>() {
    switch (coupling) {
      case Coupling::none:
      case Coupling::paper:  // per particle, after the pair sums
        by_correction.template operator()<V, A, E, Coupling::none>();
        break;
      case Coupling::pairwise:
        by_correction.template operator()<V, A, E, Coupling::pairwise>();
        break;
    }
  };
  auto by_energy = [&]<bool V, bool A>() {
    energy ? by_coupling.template operator()<V, A, true>()
           : by_coupling.template operator()<V, A, false>();
  };
  auto by_stress = [&]<bool V>() {
    artificial_stress ? by_energy.template operator()<V, true>()
                      : by_energy.template operator()<V, false>();
  };
  viscosity ? by_stress.template operator()<true>() : by_stress.template operator()<false>();
}

}  // namespace iksph
