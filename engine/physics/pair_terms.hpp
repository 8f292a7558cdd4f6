// The pair terms of the IKSPH rates (DESIGN.md 1.3, 1.5; the source's eq. 5 and 11-12),
// written once for both paths that evaluate them: RatePair (rate_pair.hpp) takes one pair at a
// time with V = Real, RatePairLanes (rate_pair_lanes.hpp) eight candidates at a time with
// V = an AVX-512 vector of doubles and a mask of the lanes within the support.
//   continuity  drho_i = sum_j m_j v_ij . G_ij
//   momentum    dv_i   = sum_j m_j (S_i + S_j - Pi_ij I + (R_i + R_j) f_ij^n) G_ij
//   energy      de_i   = -1/2 sum_j m_j (S_i + S_j - Pi_ij I + ...) : (v_ij (x) G_ij)
//   vel. grad.  L_i^ab = -sum_j (m_j / rho_j) v_ij^a G_ij^b,       S = sigma / rho^2
// with G_ij = eta_i g_ij ("paper", applied per particle after the sums: it scales all of i's
// rates alike) or eta_i eta_j g_ij ("pairwise", per pair), g_ij = grad_i W_ij. The corrected
// formulation (formulation.hpp) takes, in place of the continuity and the momentum's S,
//   momentum    dv_i   = sum_j (V_j / rho_i) (Q_i + Q_j - rho_i rho_j (Pi_ij I - ...)) G_ij
// with Q = sigma M^-1 (not symmetric), the same tensor in the energy, and its continuity
// per particle from the corrected velocity gradient (gradient_correction.hpp).
// Each pair is evaluated once and written to both particles (g_ji = -g_ij, v_ji = -v_ij).
// Every optional term is a template flag, so an effect that is off costs no instruction.
//
// A new pair term is written here only: its flag in PairTerms and with_pair_terms, its
// inputs in RatePairData and PairOwn, its arithmetic in add_pair_terms(); both paths then have
// it (the skeleton fills RatePairData, Simulation::accumulate_pair_terms). The path supplies
// `Partner`, particle j's side:
//   V load(const Real* field)            j's value (the lanes': eight partners, masked)
//   void add(Real* field, V value)       adds to j's sum
//   void add_own(V& sum, V f, V value)   sum += f value, in the pair's lanes only
//   void subtract_own(V& sum, V f, V value)
//   static V splat(Real), V min_zero(V), and V kernel_ratio(): W(r_ij) / W(dx) for the
//   artificial stress (RatePair only: the lanes do not take that term).
#pragma once

#include "engine/core/tensor.hpp"
#include "engine/core/types.hpp"
#include "engine/modules/registry.hpp"
#include "engine/physics/formulation.hpp"

namespace iksph {

template <bool Viscosity, bool ArtificialStress, bool Energy, Coupling Eta, PairGradient G>
struct PairTerms {
  static constexpr bool viscosity = Viscosity;
  static constexpr bool artificial_stress = ArtificialStress;
  static constexpr bool energy = Energy;
  static constexpr Coupling coupling = Eta;
  static constexpr PairGradient gradient = G;
  static constexpr bool mean_corrected = G == PairGradient::mean_corrected;
  static constexpr bool corrected = G == PairGradient::corrected;
};

// Calls fn.template operator()<Terms>() with the flags the effects ask for: the one runtime
// branch of a step, taken once before the pair loop.
template <class Fn>
void with_pair_terms(bool viscosity, bool artificial_stress, bool energy, Coupling coupling,
                     PairGradient gradient, Fn&& fn) {
  auto by_correction = [&]<bool V, bool A, bool E, Coupling C>() {
    switch (gradient) {
      case PairGradient::plain:
        fn.template operator()<PairTerms<V, A, E, C, PairGradient::plain>>();
        break;
      case PairGradient::mean_corrected:
        fn.template operator()<PairTerms<V, A, E, C, PairGradient::mean_corrected>>();
        break;
      case PairGradient::corrected:
        fn.template operator()<PairTerms<V, A, E, C, PairGradient::corrected>>();
        break;
    }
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
  std::array<const Real* __restrict, NS> inverse_moment{};  // mean-corrected only
  // the corrected formulation only: Q = sigma M^-1 (row-major) and 1 / rho at mid-step
  std::array<const Real* __restrict, D * D> corrected_stress{};
  const Real* __restrict inverse_density = nullptr;
  // outputs
  Real* __restrict drho = nullptr;
  std::array<Real* __restrict, D> acceleration{};
  std::array<Real* __restrict, D * D> velocity_gradient{};
  Real* __restrict denergy = nullptr;
  // constants
  Real h = 0;
  Real spread_floor = 0;  // 0.01 h^2 in the viscosity's mu, worked out once
  Real alpha = 0, beta = 0;
  Real inv_w_dx = 0;  // 1 / W(dx), for f_ij = W(r) / W(dx)
  int stress_exponent = 4;

  void set_smoothing_length(Real smoothing_length) {
    h = smoothing_length;
    spread_floor = Real(0.01) * h * h;
  }
};

// Particle i's inputs, read once for all its pairs, and its sums, kept in registers until the
// path flushes them.
template <int D, class V>
struct PairOwn {
  static constexpr int NS = symmetric_components<D>;
  V v[D];
  V specific_stress[NS], artificial_stress[NS], inverse_moment[NS];
  V corrected_stress[D * D];
  V rho, mass, volume, sound_speed, eta, inverse_density;
  V drho, denergy;
  V acceleration[D];
  V velocity_gradient[D * D];
};

// i's inputs as `splat` makes them (a copy per lane, or the value itself), its sums zero; an
// input the terms do not read is zero (eta: one).
template <int D, class Terms, class V, class Splat>
PairOwn<D, V> pair_own(const RatePairData<D>& d, Index i, Splat splat) {
  constexpr int NS = symmetric_components<D>;
  PairOwn<D, V> o;
  for (int k = 0; k < D; ++k)
    o.v[k] = splat(d.v[k][i]);
  for (int k = 0; k < NS; ++k) {
    o.specific_stress[k] = splat(Terms::corrected ? 0 : d.specific_stress[k][i]);
    o.artificial_stress[k] = splat(Terms::artificial_stress ? d.artificial_stress[k][i] : 0);
    o.inverse_moment[k] = splat(Terms::mean_corrected ? d.inverse_moment[k][i] : 0);
  }
  for (int k = 0; k < D * D; ++k)
    o.corrected_stress[k] = splat(Terms::corrected ? d.corrected_stress[k][i] : 0);
  o.inverse_density = splat(Terms::corrected ? d.inverse_density[i] : 0);
  o.rho = splat(d.rho[i]);
  o.mass = splat(d.mass[i]);
  o.volume = splat(d.volume[i]);
  o.sound_speed = splat(Terms::viscosity ? d.sound_speed[i] : 0);
  o.eta = splat(Terms::coupling == Coupling::pairwise ? d.eta[i] : 1);
  o.drho = o.denergy = splat(0);
  for (V& a : o.acceleration)
    a = splat(0);
  for (V& l : o.velocity_gradient)
    l = splat(0);
  return o;
}

template <int D, class V>
[[gnu::always_inline]] inline V dot(const V (&a)[D], const V (&b)[D]) {
  V sum = a[0] * b[0];
  for (int k = 1; k < D; ++k)
    sum = sum + a[k] * b[k];
  return sum;
}

// s g for a symmetric s stored as in tensor.hpp, as scalar sums row by row.
template <int D, class V>
[[gnu::always_inline]] inline void symmetric_times(const V (&s)[symmetric_components<D>],
                                                   const V (&g)[D], V (&out)[D]) {
  for (int p = 0; p < D; ++p) {
    V sum = s[sym_index<D>(p, 0)] * g[0];
    for (int q = 1; q < D; ++q)
      sum = sum + s[sym_index<D>(p, q)] * g[q];
    out[p] = sum;
  }
}

// Pi_ij of the artificial viscosity (DESIGN.md 1.5), zero for receding pairs.
template <int D, class Partner, class V>
[[gnu::always_inline]] inline V viscous_pressure(const RatePairData<D>& d, const PairOwn<D, V>& o,
                                                 const Partner& j, V v_dot_x, V r2) {
  const auto all = [](Real x) { return Partner::splat(x); };
  // Only approaching pairs are damped: mu = 0 for the others. Without a branch: once a body
  // moves, the sign of v_ij . x_ij no longer follows the lattice and a branch on it
  // mispredicts (perf/RESULTS.md).
  const V approach = Partner::min_zero(v_dot_x);
  // mu = h vx / (r2 + 0.01 h^2) and the division by the mean density share one reciprocal:
  // divisions are much of a pair's cost.
  const V spread = r2 + all(d.spread_floor);
  const V rho = all(0.5) * (o.rho + j.load(d.rho));
  const V inverse = all(1) / (spread * rho);
  const V mu = all(d.h) * approach * rho * inverse;
  const V c = all(0.5) * (o.sound_speed + j.load(d.sound_speed));
  return (all(-d.alpha) * c * mu + all(d.beta) * mu * mu) * (spread * inverse);
}

// f_ij^n of the artificial stress, f_ij = W(r_ij) / W(dx).
template <int D, class Partner>
[[gnu::always_inline]] inline auto artificial_stress_weight(const RatePairData<D>& d,
                                                            const Partner& j) {
  const auto f = j.kernel_ratio();
  auto fn = Partner::splat(1);
  for (int k = 0; k < d.stress_exponent; ++k)
    fn = fn * f;
  return fn;
}

// The corrected formulation's momentum vector (Q_i + Q_j - rho_i rho_j (Pi_ij I - (R_i + R_j)
// f^n)) g_ij. The viscosity and the artificial stress keep the paper's force exactly: written
// with the V_i V_j of this form, their S-like terms carry rho_i rho_j. The viscous part acts
// along x_ij, so the torque stays zero with it.
template <int D, class Terms, class Partner, class V>
[[gnu::always_inline]] inline void corrected_momentum(const RatePairData<D>& d,
                                                      const PairOwn<D, V>& o, const Partner& j,
                                                      const V (&vij)[D], const V (&xij)[D], V r2,
                                                      const V (&g)[D], V (&ag)[D]) {
  V a[D * D];  // row-major, not symmetric
  for (int k = 0; k < D * D; ++k)
    a[k] = o.corrected_stress[k] + j.load(d.corrected_stress[k]);
  if constexpr (Terms::viscosity || Terms::artificial_stress) {
    const V densities = o.rho * j.load(d.rho);
    if constexpr (Terms::viscosity) {
      const V pi = densities * viscous_pressure(d, o, j, dot<D>(vij, xij), r2);
      for (int k = 0; k < D; ++k)
        a[k * D + k] = a[k * D + k] - pi;
    }
    if constexpr (Terms::artificial_stress) {
      const V fn = densities * artificial_stress_weight(d, j);
      for (int p = 0; p < D; ++p)
        for (int q = 0; q < D; ++q)
          a[p * D + q] = a[p * D + q] + fn * (o.artificial_stress[sym_index<D>(p, q)] +
                                              j.load(d.artificial_stress[sym_index<D>(p, q)]));
    }
  }
  for (int p = 0; p < D; ++p) {
    V sum = a[p * D] * g[0];
    for (int q = 1; q < D; ++q)
      sum = sum + a[p * D + q] * g[q];
    ag[p] = sum;
  }
}

// The momentum and the energy of a pair to both sides: i's sums take side_i, j's side_j.
template <int D, class Terms, class Partner, class V>
[[gnu::always_inline]] inline void add_momentum_and_energy(const RatePairData<D>& d,
                                                           PairOwn<D, V>& o, const Partner& j,
                                                           const V (&vij)[D], const V (&ag)[D],
                                                           V side_i, V side_j) {
  for (int k = 0; k < D; ++k) {
    j.add_own(o.acceleration[k], side_i, ag[k]);
    j.add(d.acceleration[k], -(side_j * ag[k]));
  }
  if constexpr (Terms::energy) {
    const V work = Partner::splat(0.5) * dot<D>(vij, ag);
    j.subtract_own(o.denergy, side_i, work);
    j.add(d.denergy, -(side_j * work));
  }
}

// The terms of the pair (i, j) with x_ij, |x_ij|^2 and g_ij = x_ij gradient_factor, added to
// i's sums in `o` and to j's in memory through `j`.
// Always inlined into the path's pair loop: a call per pair (or per eight) would pass i's sums
// and the vectors through memory.
template <int D, class Terms, class Partner, class V>
[[gnu::always_inline]] inline void add_pair_terms(const RatePairData<D>& d, PairOwn<D, V>& o,
                                                  const Partner& j, const V (&xij)[D], V r2,
                                                  V gradient_factor) {
  constexpr int NS = symmetric_components<D>;
  const auto all = [](Real x) { return Partner::splat(x); };
  V g[D], vij[D];
  for (int k = 0; k < D; ++k) {
    g[k] = xij[k] * gradient_factor;
    vij[k] = o.v[k] - j.load(d.v[k]);
  }
  // Each term is computed once, unscaled, and the two sides take it with their factor: the
  // masses (or volumes), times eta_i eta_j under the pairwise coupling. The paper coupling's
  // eta_i scales every rate of i alike, so it is applied once per particle after the sums.
  // The factors are loaded where they are used: live from the start, they would take
  // registers the lanes' terms need.
  const auto coupled = [&](V factor) {
    if constexpr (Terms::coupling == Coupling::pairwise)
      return factor * (o.eta * j.load(d.eta));
    else
      return factor;
  };
  V ag[D];  // the momentum's vector, the pair tensor times the gradient
  if constexpr (Terms::corrected) {
    corrected_momentum<D, Terms>(d, o, j, vij, xij, r2, g, ag);
    // m_i a_i = V_i V_j (...) g: i's side V_j / rho_i, j's V_i / rho_j. No continuity here:
    // it is -rho tr(L M^-1) per particle.
    const V side_i = coupled(j.load(d.volume) * o.inverse_density);
    const V side_j = coupled(o.volume * j.load(d.inverse_density));
    add_momentum_and_energy<D, Terms>(d, o, j, vij, ag, side_i, side_j);
  } else {
    // The velocity gradient takes the plain g (corrected per particle afterwards); the
    // conservative sums take the corrected, still antisymmetric, g~ when the effect is on.
    V gc[D];
    if constexpr (Terms::mean_corrected) {
      V mean_moment[NS];
      for (int k = 0; k < NS; ++k)
        mean_moment[k] = all(0.5) * (o.inverse_moment[k] + j.load(d.inverse_moment[k]));
      symmetric_times<D>(mean_moment, g, gc);
    } else {
      for (int k = 0; k < D; ++k)
        gc[k] = g[k];
    }

    V a[NS];  // the pair's tensor S_i + S_j - Pi_ij I + (R_i + R_j) f^n, symmetric
    for (int k = 0; k < NS; ++k)
      a[k] = o.specific_stress[k] + j.load(d.specific_stress[k]);
    if constexpr (Terms::viscosity) {
      const V pi = viscous_pressure(d, o, j, dot<D>(vij, xij), r2);
      for (int k = 0; k < D; ++k)
        a[sym_index<D>(k, k)] = a[sym_index<D>(k, k)] - pi;
    }
    if constexpr (Terms::artificial_stress) {
      const V fn = artificial_stress_weight(d, j);
      for (int k = 0; k < NS; ++k)
        a[k] = a[k] + fn * (o.artificial_stress[k] + j.load(d.artificial_stress[k]));
    }
    symmetric_times<D>(a, gc, ag);

    const V side_i = coupled(j.load(d.mass)), side_j = coupled(o.mass);
    const V divergence = dot<D>(vij, gc);
    j.add_own(o.drho, side_i, divergence);
    j.add(d.drho, side_j * divergence);
    add_momentum_and_energy<D, Terms>(d, o, j, vij, ag, side_i, side_j);
  }
  const V volume_i = coupled(j.load(d.volume)), volume_j = coupled(o.volume);
  for (int p = 0; p < D; ++p)
    for (int q = 0; q < D; ++q) {
      const V outer = vij[p] * g[q];
      j.subtract_own(o.velocity_gradient[p * D + q], volume_i, outer);
      j.add(d.velocity_gradient[p * D + q], -(volume_j * outer));
    }
}

}  // namespace iksph
