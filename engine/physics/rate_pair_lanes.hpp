// The pair terms of rate_pair.hpp for 2D in double, eight candidates at a time with AVX-512:
// the functor takes each range of i's candidates straight from the cell-sorted arrays (the
// partners of a range are adjacent in memory), tests the distance in vector lanes and works
// out the terms of the pairs within the support, masked, with no gathering of the pairs
// first. Partner j's inputs come in with one load per array for eight candidates and its sums
// go back with one masked store; gathers and scatters, which fetch about one element per cycle
// on this machine, are never used (perf/RESULTS.md). About one lane in three holds a pair,
// yet it takes the pit's pairs in less than half the time of RatePair's one-pair-at-a-time
// body, because that body's cost was its ~110 scalar instructions a pair.
//
// i's sums build up in lanes and are added across the lanes at flush, so they round unlike
// RatePair's; the result does not depend on the thread count (the traversal is the same) and
// agrees with RatePair to round-off (tests/unit/physics/test_rate_pair_lanes.cpp).
// Covers the effects the pit uses (viscosity, energy, any coupling applied per particle);
// artificial stress, the pairwise coupling, gradient correction and cracks take RatePair.
#pragma once

#include "engine/physics/rate_pair.hpp"

#if defined(__AVX512F__) && !defined(IKSPH_SINGLE_PRECISION)
#include <immintrin.h>
#define IKSPH_RATE_PAIR_LANES 1
#else
#define IKSPH_RATE_PAIR_LANES 0
#endif

namespace iksph {

template <int D, class Terms>
inline constexpr bool rate_pair_in_lanes =
    IKSPH_RATE_PAIR_LANES&& D == 2 && std::is_same_v<Real, double> && !Terms::artificial_stress &&
    Terms::coupling != Coupling::pairwise && !Terms::gradient_correction;

#if IKSPH_RATE_PAIR_LANES

template <class Terms>
struct RatePairLanes {
  using V = __m512d;  // GCC's vector type: + - * / act lane by lane
  RatePairData<2> d;
  // The kernel's and the viscosity's constants, worked out once.
  Real inv_h, near_scale, far_scale, spread_floor;

  RatePairLanes(const RatePairData<2>& data, const CubicSpline<2>& kernel)
      : d(data),
        inv_h(1 / kernel.h()),
        near_scale(CubicSpline<2>::normalisation(kernel.h()) * inv_h * inv_h),
        far_scale(-CubicSpline<2>::normalisation(kernel.h()) * inv_h * Real(0.5)),
        spread_floor(Real(0.01) * data.h * data.h) {}

  // Particle i's inputs in every lane, and its sums lane by lane.
  struct Own {
    V x[2], v[2], stress[3], rho, mass, volume, sound_speed;
    V drho, denergy, acceleration[2], velocity_gradient[4];
  };

  static V all(Real value) { return _mm512_set1_pd(value); }
  // In a fixed order, as a tree (GCC 12 warns of _mm512_reduce_add_pd's undefined inputs).
  static Real sum_of_lanes(V v) {
    return ((v[0] + v[4]) + (v[2] + v[6])) + ((v[1] + v[5]) + (v[3] + v[7]));
  }

  Own own(Index i) const {
    Own o;
    for (int k = 0; k < 2; ++k) {
      o.x[k] = all(d.x[k][i]);
      o.v[k] = all(d.v[k][i]);
      o.acceleration[k] = all(0);
    }
    for (int k = 0; k < 3; ++k)
      o.stress[k] = all(d.specific_stress[k][i]);
    o.rho = all(d.rho[i]);
    o.mass = all(d.mass[i]);
    o.volume = all(d.volume[i]);
    o.sound_speed = all(Terms::viscosity ? d.sound_speed[i] : 0);
    o.drho = o.denergy = all(0);
    for (auto& g : o.velocity_gradient)
      g = all(0);
    return o;
  }

  void flush(const Own& o, Index i) const {
    d.drho[i] += sum_of_lanes(o.drho);
    for (int k = 0; k < 2; ++k)
      d.acceleration[k][i] += sum_of_lanes(o.acceleration[k]);
    if constexpr (Terms::energy) d.denergy[i] += sum_of_lanes(o.denergy);
    for (int k = 0; k < 4; ++k)
      d.velocity_gradient[k][i] += sum_of_lanes(o.velocity_gradient[k]);
  }

  // i's pairs among the candidates [j_begin, j_end); returns how many lie within the support
  // (coincident particles counted, though they add nothing: no direction, no gradient).
  std::size_t candidates(Own& o, Index, Index j_begin, Index j_end, Real r2max) const {
    // The arrays' addresses in registers: a copy the partners' stores cannot alias.
    const RatePairData<2> data = d;
    std::size_t kept = 0;
    for (Index j = j_begin; j < j_end; j += 8) {
      const Index left = j_end - j;
      const __mmask8 valid = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1);
      const V dx = o.x[0] - _mm512_maskz_loadu_pd(valid, data.x[0] + j);
      const V dy = o.x[1] - _mm512_maskz_loadu_pd(valid, data.x[1] + j);
      // r^2 rounded as the gathering's distance test (within_support.hpp) rounds it, so both
      // keep the same pairs: each product rounded, then the sum, never a fused multiply-add.
      constexpr int nearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
      const V r2 =
          _mm512_maskz_add_round_pd(valid, _mm512_maskz_mul_round_pd(valid, dx, dx, nearest),
                                    _mm512_maskz_mul_round_pd(valid, dy, dy, nearest), nearest);
      const __mmask8 within = _mm512_mask_cmp_pd_mask(valid, r2, all(r2max), _CMP_LT_OQ);
      if (within == 0) continue;
      kept += _mm_popcnt_u32(within);
      const __mmask8 in = _mm512_mask_cmp_pd_mask(within, r2, all(0), _CMP_NEQ_OQ);
      add_pairs(data, o, j, in, dx, dy, r2);
    }
    return kept;
  }

  // The pairs (i, j + lane) of the lanes in `in`, each term as RatePair::operator() has it.
  void add_pairs(const RatePairData<2>& d, Own& o, Index j, __mmask8 in, V dx, V dy, V r2) const {
    const auto load = [&](const Real* from) { return _mm512_maskz_loadu_pd(in, from + j); };
    const V factor = gradient_factor(r2);
    const V gx = dx * factor, gy = dy * factor;
    const V vx = o.v[0] - load(d.v[0]), vy = o.v[1] - load(d.v[1]);
    // The symmetric layout (tensor.hpp): xx, yy, xy.
    V a00 = o.stress[0] + load(d.specific_stress[0]);
    V a11 = o.stress[1] + load(d.specific_stress[1]);
    const V a01 = o.stress[2] + load(d.specific_stress[2]);
    if constexpr (Terms::viscosity) {
      const V pi = viscous_pressure(d, o, load, vx * dx + vy * dy, r2);
      a00 -= pi;
      a11 -= pi;
    }
    const V fx = a00 * gx + a01 * gy, fy = a01 * gx + a11 * gy;
    const V side_i = load(d.mass), side_j = o.mass;
    const V divergence = vx * gx + vy * gy;
    o.drho = _mm512_mask3_fmadd_pd(side_i, divergence, o.drho, in);
    add_to_partners(d.drho + j, in, side_j * divergence);
    o.acceleration[0] = _mm512_mask3_fmadd_pd(side_i, fx, o.acceleration[0], in);
    o.acceleration[1] = _mm512_mask3_fmadd_pd(side_i, fy, o.acceleration[1], in);
    add_to_partners(d.acceleration[0] + j, in, -(side_j * fx));
    add_to_partners(d.acceleration[1] + j, in, -(side_j * fy));
    if constexpr (Terms::energy) {
      const V work = all(0.5) * (vx * fx + vy * fy);
      o.denergy = _mm512_mask3_fnmadd_pd(side_i, work, o.denergy, in);
      add_to_partners(d.denergy + j, in, -(side_j * work));
    }
    const V volume_i = load(d.volume), volume_j = o.volume;
    const V outer[4] = {vx * gx, vx * gy, vy * gx, vy * gy};
    for (int k = 0; k < 4; ++k) {
      o.velocity_gradient[k] =
          _mm512_mask3_fnmadd_pd(volume_i, outer[k], o.velocity_gradient[k], in);
      add_to_partners(d.velocity_gradient[k] + j, in, -(volume_j * outer[k]));
    }
  }

  // Eight partners are eight adjacent particles: one masked load and store each.
  static void add_to_partners(Real* at, __mmask8 in, V value) {
    _mm512_mask_storeu_pd(at, in, _mm512_maskz_loadu_pd(in, at) + value);
  }

  // CubicSpline::from_squared in lanes (both pieces, one kept).
  V gradient_factor(V r2) const {
    const V r = _mm512_maskz_sqrt_pd(0xff, r2);  // the zero-masked forms: see sum_of_lanes
    const V q = r * all(inv_h);
    const V t = all(2) - q;
    const V near = all(near_scale) * (all(-2) + all(1.5) * q);
    const V far = all(far_scale) * t * t * (r / r2);
    return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(q, all(1), _CMP_LT_OQ), far, near);
  }

  // Pi_ij of the artificial viscosity (RatePair::pair_tensor), zero for receding pairs.
  template <class Load>
  V viscous_pressure(const RatePairData<2>& d, const Own& o, const Load& load, V v_dot_x,
                     V r2) const {
    const V approach = _mm512_maskz_min_pd(0xff, v_dot_x, all(0));
    const V spread = r2 + all(spread_floor);
    const V rho = all(0.5) * (o.rho + load(d.rho));
    const V inverse = all(1) / (spread * rho);
    const V mu = all(d.h) * approach * rho * inverse;
    const V c = all(0.5) * (o.sound_speed + load(d.sound_speed));
    return (all(-d.alpha) * c * mu + all(d.beta) * mu * mu) * (spread * inverse);
  }
};

#endif

}  // namespace iksph
