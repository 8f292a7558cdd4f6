// The pair terms of rate_pair.hpp for 2D in double, eight candidates at a time with AVX-512:
// the functor takes each range of i's candidates straight from the cell-sorted arrays (the
// partners of a range are adjacent in memory), tests the distance in vector lanes and works
// out the terms of the pairs within the support, masked, with no gathering of the pairs
// first. Partner j's inputs come in with one load per array for eight candidates and its sums
// go back with one masked store; gathers and scatters are never used, because they cost as
// much as the scalar loads they would replace. Many lanes hold a candidate outside the
// support, yet the pair phase is faster than RatePair's scalar terms, whose cost is their
// instruction count a pair; the measurements are in perf/RESULTS.md.
//
// The per-pair values round a little unlike RatePair's (fused multiply-adds, r / r^2), and
// i's sums build up in lanes and are added across the lanes at flush; the pairs are the same
// (the shared distance test, within_support.hpp), the result does not depend on the thread
// count (the traversal is the same) and agrees with RatePair to round-off
// (tests/unit/physics/test_rate_pair_lanes.cpp, in the builds with AVX-512: release).
// Covers the effects the pit uses (viscosity, energy, any coupling applied per particle);
// artificial stress, the pairwise coupling, gradient correction and cracks take RatePair.
#pragma once

#include "engine/neighbours/within_support.hpp"
#include "engine/physics/rate_pair.hpp"

// The lanes stand on the shared distance test: AVX-512 in double precision.
#define IKSPH_RATE_PAIR_LANES IKSPH_EIGHT_CANDIDATES

namespace iksph {

// Whether a step's pair terms take the lanes (double precision is in the macro).
template <int D, class Terms>
inline constexpr bool rate_pair_in_lanes = bool(IKSPH_RATE_PAIR_LANES) && D == 2 &&
                                           !Terms::artificial_stress
                                           && Terms::coupling != Coupling::pairwise &&
                                           !Terms::gradient_correction;

#if IKSPH_RATE_PAIR_LANES

template <class Terms>
struct RatePairLanes {
  using V = __m512d;  // GCC's vector type: + - * / act lane by lane
  RatePairData<2> d;
  // The kernel's and the viscosity's constants, worked out once.
  CubicSpline<2>::FactorScales kernel_scales;
  Real spread_floor;

  RatePairLanes(const RatePairData<2>& data, const CubicSpline<2>& kernel)
      : d(data),
        kernel_scales(kernel.factor_scales()),
        spread_floor(Real(0.01) * data.h * data.h) {}

  // Particle i's inputs in every lane, and its eight sums lane by lane.
  static constexpr int sum_drho = 0, sum_acceleration = 1, sum_velocity_gradient = 3,
                       sum_energy = 7;
  struct Own {
    V v[2], stress[3], rho, mass, volume, sound_speed;
    V sum[8];
  };

  static V all(Real value) { return _mm512_set1_pd(value); }
  // The zero-masked forms with every lane set (0xff) stand for the plain intrinsics, whose
  // undefined inputs GCC 12 warns of.

  Own own(Index i) const {
    Own o;
    for (int k = 0; k < 2; ++k)
      o.v[k] = all(d.v[k][i]);
    for (int k = 0; k < 3; ++k)
      o.stress[k] = all(d.specific_stress[k][i]);
    o.rho = all(d.rho[i]);
    o.mass = all(d.mass[i]);
    o.volume = all(d.volume[i]);
    o.sound_speed = all(Terms::viscosity ? d.sound_speed[i] : 0);
    for (V& s : o.sum)
      s = all(0);
    return o;
  }

  void flush(const Own& o, Index i) const {
    alignas(64) Real total[8];
    _mm512_store_pd(total, sums_across_lanes(o.sum));
    d.drho[i] += total[sum_drho];
    for (int k = 0; k < 2; ++k)
      d.acceleration[k][i] += total[sum_acceleration + k];
    for (int k = 0; k < 4; ++k)
      d.velocity_gradient[k][i] += total[sum_velocity_gradient + k];
    if constexpr (Terms::energy) d.denergy[i] += total[sum_energy];
  }

  // Lane k of the result: the sum of s[k]'s lanes, all eight at once, in a fixed order (three
  // rounds of pairing lanes, then 128- and 256-bit halves). A tree per vector took a quarter
  // of the pair phase's instructions.
  static V sums_across_lanes(const V (&s)[8]) {
    V pairs[4], quads[2];
    for (int m = 0; m < 4; ++m)  // [a0+a1, b0+b1, a2+a3, b2+b3, ...] of a = s[2m], b = s[2m+1]
      pairs[m] = _mm512_maskz_unpacklo_pd(0xff, s[2 * m], s[2 * m + 1]) +
                 _mm512_maskz_unpackhi_pd(0xff, s[2 * m], s[2 * m + 1]);
    for (int m = 0; m < 2; ++m)
      quads[m] = blocks<even_blocks>(pairs[2 * m], pairs[2 * m + 1]) +
                 blocks<odd_blocks>(pairs[2 * m], pairs[2 * m + 1]);
    return blocks<even_blocks>(quads[0], quads[1]) + blocks<odd_blocks>(quads[0], quads[1]);
  }

  // 128-bit blocks 0, 2 of a then of b, or 1, 3.
  static constexpr int even_blocks = 0x88, odd_blocks = 0xdd;
  template <int Which>
  static V blocks(V a, V b) {
    return _mm512_maskz_shuffle_f64x2(0xff, a, b, Which);
  }

  // i's pairs among the candidates [j_begin, j_end); returns how many lie within the support
  // (coincident particles counted, though they add nothing: no direction, no gradient).
  std::size_t candidates(Own& o, Index i, const PositionView<2>& pos, Index j_begin, Index j_end,
                         Real r2max) const {
    // The arrays' addresses in registers: a copy the partners' stores cannot alias.
    const RatePairData<2> data = d;
    const double* const x[2] = {pos.x[0], pos.x[1]};
    const V x0 = all(x[0][i]), y0 = all(x[1][i]), limit = all(r2max);
    std::size_t kept = 0;
    for (Index j = j_begin; j < j_end; j += 8) {
      const EightCandidates c = eight_candidates(x, x0, y0, j, j_end, limit);
      if (c.within == 0) continue;
      kept += _mm_popcnt_u32(c.within);
      const __mmask8 in = _mm512_mask_cmp_pd_mask(c.within, c.r2, all(0), _CMP_NEQ_OQ);
      add_pairs(data, o, j, in, c.dx, c.dy, c.r2);
    }
    return kept;
  }

  // The pairs (i, j + lane) of the lanes in `in`, each term as RatePair::operator() has it.
  void add_pairs(const RatePairData<2>& data, Own& o, Index j, __mmask8 in, V dx, V dy,
                 V r2) const {
    const auto load = [&](const Real* from) { return _mm512_maskz_loadu_pd(in, from + j); };
    const V factor = gradient_factor(in, r2);
    const V gx = dx * factor, gy = dy * factor;
    const V vx = o.v[0] - load(data.v[0]), vy = o.v[1] - load(data.v[1]);
    // The symmetric layout (tensor.hpp): xx, yy, xy.
    V a00 = o.stress[0] + load(data.specific_stress[0]);
    V a11 = o.stress[1] + load(data.specific_stress[1]);
    const V a01 = o.stress[2] + load(data.specific_stress[2]);
    if constexpr (Terms::viscosity) {
      const V pi = viscous_pressure(data, o, load, vx * dx + vy * dy, r2);
      a00 -= pi;
      a11 -= pi;
    }
    const V fx = a00 * gx + a01 * gy, fy = a01 * gx + a11 * gy;
    const V side_i = load(data.mass), side_j = o.mass;
    const V divergence = vx * gx + vy * gy;
    o.sum[sum_drho] = _mm512_mask3_fmadd_pd(side_i, divergence, o.sum[sum_drho], in);
    add_to_partners(data.drho + j, in, side_j * divergence);
    V& ax = o.sum[sum_acceleration];
    V& ay = o.sum[sum_acceleration + 1];
    ax = _mm512_mask3_fmadd_pd(side_i, fx, ax, in);
    ay = _mm512_mask3_fmadd_pd(side_i, fy, ay, in);
    add_to_partners(data.acceleration[0] + j, in, -(side_j * fx));
    add_to_partners(data.acceleration[1] + j, in, -(side_j * fy));
    if constexpr (Terms::energy) {
      const V work = all(0.5) * (vx * fx + vy * fy);
      o.sum[sum_energy] = _mm512_mask3_fnmadd_pd(side_i, work, o.sum[sum_energy], in);
      add_to_partners(data.denergy + j, in, -(side_j * work));
    }
    const V volume_i = load(data.volume), volume_j = o.volume;
    const V outer[4] = {vx * gx, vx * gy, vy * gx, vy * gy};
    for (int k = 0; k < 4; ++k) {
      V& l = o.sum[sum_velocity_gradient + k];
      l = _mm512_mask3_fnmadd_pd(volume_i, outer[k], l, in);
      add_to_partners(data.velocity_gradient[k] + j, in, -(volume_j * outer[k]));
    }
  }

  // Eight partners are eight adjacent particles: one masked load and store each.
  static void add_to_partners(Real* at, __mmask8 in, V value) {
    _mm512_mask_storeu_pd(at, in, _mm512_maskz_loadu_pd(in, at) + value);
  }

  // CubicSpline::from_squared in lanes (both pieces, one kept), in the lanes of `in` only (no
  // 0/0 from empty lanes to raise a flag).
  V gradient_factor(__mmask8 in, V r2) const {
    const V r = _mm512_maskz_sqrt_pd(in, r2);
    const V q = r * all(kernel_scales.inv_h);
    const V t = all(2) - q;
    const V near = all(kernel_scales.near) * (all(-2) + all(1.5) * q);
    const V far = all(kernel_scales.far) * t * t * _mm512_maskz_div_pd(in, r, r2);
    return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(q, all(1), _CMP_LT_OQ), far, near);
  }

  // Pi_ij of the artificial viscosity (RatePair::pair_tensor), zero for receding pairs.
  template <class Load>
  V viscous_pressure(const RatePairData<2>& data, const Own& o, const Load& load, V v_dot_x,
                     V r2) const {
    const V approach = _mm512_maskz_min_pd(0xff, v_dot_x, all(0));
    const V spread = r2 + all(spread_floor);
    const V rho = all(0.5) * (o.rho + load(data.rho));
    const V inverse = all(1) / (spread * rho);
    const V mu = all(data.h) * approach * rho * inverse;
    const V c = all(0.5) * (o.sound_speed + load(data.sound_speed));
    return (all(-data.alpha) * c * mu + all(data.beta) * mu * mu) * (spread * inverse);
  }
};

#endif

}  // namespace iksph
