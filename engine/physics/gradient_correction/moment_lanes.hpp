// The gradient correction's moment pass (gradient_correction.hpp, MomentPair) for 2D in double,
// eight candidates at a time with AVX-512, as the rate terms take them (rate_pair_lanes.hpp):
// each range of i's candidates straight from the cell-sorted arrays, the partners' sums in
// masked lanes. The same pairs as MomentPair; the sums round a little otherwise (fused
// multiply-adds, i's sums added across the lanes at flush) and agree with it to round-off
// (tests/unit/physics/test_rate_pair_lanes.cpp). The corrected formulation runs this pass every
// step, so it is the part of its cost that the rate terms' lanes do not cover.
#pragma once

#include <type_traits>

#include "engine/neighbours/within_support.hpp"
#include "engine/physics/gradient_correction/gradient_correction.hpp"
#include "engine/physics/rate_pair_lanes.hpp"

namespace iksph {

#if IKSPH_EIGHT_CANDIDATES

struct MomentLanes {
  using V = __m512d;
  MomentPair<2> d;
  CubicSpline<2>::FactorScales scales;

  explicit MomentLanes(const MomentPair<2>& pair) : d(pair), scales(pair.kernel.factor_scales()) {}

  struct Own {
    V moment[3];
    V volume;
  };
  Own own(Index i) const {
    Own o;
    for (V& m : o.moment)
      m = _mm512_set1_pd(0);
    o.volume = _mm512_set1_pd(d.volume[i]);
    return o;
  }
  void flush(const Own& o, Index i) const {
    for (int k = 0; k < 3; ++k)
      d.moment[k][i] += _mm512_reduce_add_pd(o.moment[k]);
  }

  [[gnu::always_inline]] std::size_t candidates(Own& o, Index i, const PositionView<2>& pos,
                                                Index j_begin, Index j_end, Real r2max) const {
    const MomentPair<2> data = d;  // addresses in registers, unaliased by the stores
    const double* const x[2] = {pos.x[0], pos.x[1]};
    const V xi = _mm512_set1_pd(x[0][i]), yi = _mm512_set1_pd(x[1][i]);
    const V limit = _mm512_set1_pd(r2max);
    std::size_t kept = 0;
    for (Index j = j_begin; j < j_end; j += 8) {
      const EightCandidates c = eight_candidates(x, xi, yi, j, j_end, limit);
      if (c.within == 0) continue;
      kept += _mm_popcnt_u32(c.within);
      // Coincident partners have no direction: no term.
      const __mmask8 in = _mm512_mask_cmp_pd_mask(c.within, c.r2, _mm512_set1_pd(0), _CMP_NEQ_OQ);
      const V f = lane_gradient_factor(scales, in, c.r2);
      const V vi = _mm512_mul_pd(_mm512_maskz_loadu_pd(in, data.volume + j), f);
      const V vj = _mm512_mul_pd(o.volume, f);
      const V xij[2] = {c.dx, c.dy};
      for (int p = 0; p < 2; ++p)
        for (int q = p; q < 2; ++q) {
          const V xx = _mm512_mul_pd(xij[p], xij[q]);
          Real* const theirs = data.moment[sym_index<2>(p, q)] + j;
          o.moment[sym_index<2>(p, q)] =
              _mm512_mask3_fnmadd_pd(vi, xx, o.moment[sym_index<2>(p, q)], in);
          _mm512_mask_storeu_pd(theirs, in,
                                _mm512_fnmadd_pd(vj, xx, _mm512_maskz_loadu_pd(in, theirs)));
        }
    }
    return kept;
  }
};

// The lanes' type for D, void where there are none (Simulation takes MomentPair there).
template <int D>
using MomentLanesOf = std::conditional_t<D == 2, MomentLanes, void>;

#else

template <int D>
using MomentLanesOf = void;

#endif

}  // namespace iksph
