// The pair terms of pair_terms.hpp in 2D and 3D in double, eight candidates at a time with
// AVX-512:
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
// Takes every term but the artificial stress, whose kernel value W(r) has no lane form yet;
// that term and cracks (the crack filter takes pairs one by one) take RatePair. In 3D the
// distance test's r^2 may round unlike the gathered path's (within_support.hpp), so a pair
// within an ulp of the support's radius may be kept by one path alone; it adds nothing to
// first order.
#pragma once

#include "engine/neighbours/within_support.hpp"
#include "engine/physics/rate_pair.hpp"

// The lanes stand on the shared distance test: AVX-512 in double precision.
#define IKSPH_RATE_PAIR_LANES IKSPH_EIGHT_CANDIDATES

namespace iksph {

// Whether a step's pair terms take the lanes (double precision is in the macro).
template <int D, class Terms>
inline constexpr bool rate_pair_in_lanes = bool(IKSPH_RATE_PAIR_LANES) && (D == 2 || D == 3) &&
                                           !Terms::artificial_stress;

#if IKSPH_RATE_PAIR_LANES

// CubicSpline::from_squared in lanes (both pieces, one kept), in the lanes of `in` only (no
// 0/0 from empty lanes to raise a flag). Shared with the hourglass passes' lanes.
template <class FactorScales>
inline __m512d lane_gradient_factor(const FactorScales& k, __mmask8 in, __m512d r2_in) {
  typedef double V __attribute__((vector_size(64)));
  const auto all = [](Real value) -> V { return _mm512_set1_pd(value); };
  const V r2 = r2_in;
  const V r = _mm512_maskz_sqrt_pd(in, r2);
  const V q = r * all(k.inv_h);
  const V t = all(2) - q;
  const V near = all(k.near) * (all(-2) + all(1.5) * q);
  const V far = all(k.far) * t * t * _mm512_maskz_div_pd(in, r, r2);
  return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(q, all(1), _CMP_LT_OQ), far, near);
}

template <int D, class Terms>
struct RatePairLanes {
  // GCC's vector type (+ - * / act lane by lane): __m512d without its may_alias attribute,
  // which a template argument would drop with a warning.
  typedef double V __attribute__((vector_size(64)));
  static_assert(rate_pair_in_lanes<D, Terms>, "the lanes do not take these terms");
  RatePairData<D> d;
  typename CubicSpline<D>::FactorScales kernel_scales;  // worked out once

  RatePairLanes(const RatePairData<D>& data, const CubicSpline<D>& kernel)
      : d(data), kernel_scales(kernel.factor_scales()) {}

  using Own = PairOwn<D, V>;

  static V all(Real value) { return _mm512_set1_pd(value); }
  // The zero-masked forms with every lane set (0xff) stand for the plain intrinsics, whose
  // undefined inputs GCC 12 warns of.

  // The partners j + lane of the lanes in `in` (pair_terms.hpp): one masked load or store per
  // array for all eight, since they are adjacent particles; zero in the other lanes.
  struct Partner {
    Index j;
    __mmask8 in;
    static V splat(Real value) { return all(value); }
    static V min_zero(V value) { return _mm512_maskz_min_pd(0xff, value, all(0)); }
    V load(const Real* field) const { return _mm512_maskz_loadu_pd(in, field + j); }
    void add(Real* field, V value) const {
      _mm512_mask_storeu_pd(field + j, in, _mm512_maskz_loadu_pd(in, field + j) + value);
    }
    void add_own(V& sum, V f, V value) const { sum = _mm512_mask3_fmadd_pd(f, value, sum, in); }
    void subtract_own(V& sum, V f, V value) const {
      sum = _mm512_mask3_fnmadd_pd(f, value, sum, in);
    }
  };

  Own own(Index i) const { return pair_own<D, Terms, V>(d, i, Partner::splat); }

  // i's sums, 1 + D + D^2 + 1 of them (8 in 2D, 14 in 3D), added across their lanes eight
  // at a time.
  void flush(const Own& o, Index i) const {
    constexpr int count = 2 + D + D * D, blocks = (count + 7) / 8;
    V sums[8 * blocks];
    sums[0] = o.drho;
    for (int k = 0; k < D; ++k)
      sums[1 + k] = o.acceleration[k];
    for (int k = 0; k < D * D; ++k)
      sums[1 + D + k] = o.velocity_gradient[k];
    sums[count - 1] = o.denergy;
    for (int k = count; k < 8 * blocks; ++k)
      sums[k] = all(0);
    alignas(64) Real total[8 * blocks];
    for (int b = 0; b < blocks; ++b)
      _mm512_store_pd(total + 8 * b, sums_across_lanes(sums + 8 * b));
    d.drho[i] += total[0];
    for (int k = 0; k < D; ++k)
      d.acceleration[k][i] += total[1 + k];
    for (int k = 0; k < D * D; ++k)
      d.velocity_gradient[k][i] += total[1 + D + k];
    if constexpr (Terms::energy) d.denergy[i] += total[count - 1];
  }

  // Lane k of the result: the sum of s[k]'s lanes, all eight at once, in a fixed order (three
  // rounds of pairing lanes, then 128- and 256-bit halves). A tree per vector took a quarter
  // of the pair phase's instructions.
  static V sums_across_lanes(const V* s) {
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
  // Inlined into the traversal, where i's sums are a local whose address does not escape:
  // out of line they would go through memory at every masked store, which may alias them.
  [[gnu::always_inline]] std::size_t candidates(Own& o, Index i, const PositionView<D>& pos,
                                                Index j_begin, Index j_end, Real r2max) const {
    // The arrays' addresses in registers: a copy the partners' stores cannot alias.
    const RatePairData<D> data = d;
    const V limit = all(r2max);
    std::size_t kept = 0;
    // Written out in each dimension: a shared lambda would capture i's sums, which GCC then
    // keeps in memory (db587c2 measured 66 % on the pair phase).
    if constexpr (D == 2) {
      const double* const x[2] = {pos.x[0], pos.x[1]};
      const V x0 = all(x[0][i]), y0 = all(x[1][i]);
      for (Index j = j_begin; j < j_end; j += 8) {
        const EightCandidates c = eight_candidates(x, x0, y0, j, j_end, limit);
        if (c.within == 0) continue;
        kept += _mm_popcnt_u32(c.within);
        const __mmask8 in = _mm512_mask_cmp_pd_mask(c.within, c.r2, all(0), _CMP_NEQ_OQ);
        const V xij[2] = {c.dx, c.dy};
        add_pair_terms<2, Terms>(data, o, Partner{j, in}, xij, c.r2, gradient_factor(in, c.r2));
      }
    } else {
      const double* const x[3] = {pos.x[0], pos.x[1], pos.x[2]};
      const __m512d xi[3] = {all(x[0][i]), all(x[1][i]), all(x[2][i])};
      for (Index j = j_begin; j < j_end; j += 8) {
        const EightCandidates3 c = eight_candidates(x, xi, j, j_end, limit);
        if (c.within == 0) continue;
        kept += _mm_popcnt_u32(c.within);
        const __mmask8 in = _mm512_mask_cmp_pd_mask(c.within, c.r2, all(0), _CMP_NEQ_OQ);
        const V xij[3] = {c.d[0], c.d[1], c.d[2]};
        add_pair_terms<3, Terms>(data, o, Partner{j, in}, xij, c.r2, gradient_factor(in, c.r2));
      }
    }
    return kept;
  }

  V gradient_factor(__mmask8 in, V r2) const { return lane_gradient_factor(kernel_scales, in, r2); }
};

#endif

}  // namespace iksph
