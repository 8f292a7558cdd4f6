// The hourglass module's two pair passes (hourglass.hpp) for 2D in double, eight candidates at
// a time with AVX-512, as the rate terms take them (rate_pair_lanes.hpp): each range of i's
// candidates straight from the cell-sorted arrays, the distance test, the kernel and the
// partners' sums in masked lanes, no gathering. Same pairs as the batched passes; the sums
// round a little unlike theirs (fused multiply-adds, i's sums added across the lanes at
// flush), and agree with them to round-off (tests/unit/physics/test_hourglass_lanes.cpp).
#pragma once

#include <type_traits>

#include "engine/neighbours/within_support.hpp"
#include "engine/physics/hourglass/hourglass.hpp"
#include "engine/physics/rate_pair_lanes.hpp"

#define IKSPH_HOURGLASS_LANES IKSPH_EIGHT_CANDIDATES

#if IKSPH_HOURGLASS_LANES

namespace iksph {

namespace hourglass_lanes {

using V = __m512d;
inline V all(Real value) {
  return _mm512_set1_pd(value);
}
inline V load(__mmask8 in, const Real* field, Index j) {
  return _mm512_maskz_loadu_pd(in, field + j);
}
inline void add(__mmask8 in, Real* field, Index j, V value) {
  _mm512_mask_storeu_pd(field + j, in, _mm512_add_pd(_mm512_maskz_loadu_pd(in, field + j), value));
}
// sum += a b in the lanes of `in`.
inline void add_own(__mmask8 in, V& sum, V a, V b) {
  sum = _mm512_mask3_fmadd_pd(a, b, sum, in);
}
// The candidates of the same material as i (material ids are 32-bit: eight in 256 bits).
inline __mmask8 same_material(__mmask8 in, const Index* material, Index j, Index own) {
  const __m256i theirs = _mm256_maskz_loadu_epi32(in, material + j);
  return _mm256_mask_cmpeq_epi32_mask(in, theirs, _mm256_set1_epi32(own));
}
// Runs pair(j, candidates, in) for each eight of i's candidates [j_begin, j_end) that has
// some within the support, `in` masking those (coincident ones left out: no direction) of i's
// material; returns how many were within.
template <class Pair>
[[gnu::always_inline]] inline std::size_t each_eight(Index i, const PositionView<2>& pos,
                                                     Index j_begin, Index j_end, Real r2max,
                                                     const Index* material, Pair&& pair) {
  const double* const x[2] = {pos.x[0], pos.x[1]};
  const V xi = all(x[0][i]), yi = all(x[1][i]), limit = all(r2max);
  std::size_t kept = 0;
  for (Index j = j_begin; j < j_end; j += 8) {
    const EightCandidates c = eight_candidates(x, xi, yi, j, j_end, limit);
    if (c.within == 0) continue;
    kept += _mm_popcnt_u32(c.within);
    const __mmask8 in = same_material(_mm512_mask_cmp_pd_mask(c.within, c.r2, all(0), _CMP_NEQ_OQ),
                                      material, j, material[i]);
    if (in != 0) pair(j, c, in);
  }
  return kept;
}

}  // namespace hourglass_lanes

// Pass 1 in lanes: M_i and N_i.
struct HourglassMomentLanes {
  using V = hourglass_lanes::V;
  HourglassMomentPair<2> d;
  CubicSpline<2>::FactorScales scales;

  explicit HourglassMomentLanes(const HourglassMomentPair<2>& pair)
      : d(pair), scales(pair.kernel.factor_scales()) {}

  struct Own {
    V current[3], start[4];
    V x0[2], volume;
    Index material;
    bool intact;
  };
  Own own(Index i) const {
    using hourglass_lanes::all;
    Own o;
    for (V& m : o.current)
      m = all(0);
    for (V& n : o.start)
      n = all(0);
    o.x0[0] = all(d.x0[0][i]);
    o.x0[1] = all(d.x0[1][i]);
    o.volume = all(d.volume[i]);
    o.material = d.material[i];
    o.intact = d.member[i] != 0;
    return o;
  }
  void flush(const Own& o, Index i) const {
    for (int k = 0; k < 3; ++k)
      d.current[k][i] += _mm512_reduce_add_pd(o.current[k]);
    for (int k = 0; k < 4; ++k)
      d.start[k][i] += _mm512_reduce_add_pd(o.start[k]);
  }

  [[gnu::always_inline]] std::size_t candidates(Own& o, Index i, const PositionView<2>& pos,
                                                Index j_begin, Index j_end, Real r2max) const {
    using namespace hourglass_lanes;
    if (!o.intact) return 0;
    const HourglassMomentPair<2> data = d;  // addresses in registers, unaliased by the stores
    return each_eight(
        i, pos, j_begin, j_end, r2max, data.material,
        [&](Index j, const EightCandidates& c, __mmask8 in) {
          in = _mm512_mask_cmp_pd_mask(in, load(in, data.member, j), all(0), _CMP_NEQ_OQ);
          if (in == 0) return;
          const V f = lane_gradient_factor(scales, in, c.r2);
          const V vi = _mm512_mul_pd(load(in, data.volume, j), f), vj = _mm512_mul_pd(o.volume, f);
          const V xij[2] = {c.dx, c.dy};
          const V x0ij[2] = {_mm512_sub_pd(o.x0[0], load(in, data.x0[0], j)),
                             _mm512_sub_pd(o.x0[1], load(in, data.x0[1], j))};
          for (int p = 0; p < 2; ++p) {
            for (int q = p; q < 2; ++q) {
              const V xx = _mm512_mul_pd(xij[p], xij[q]);
              add_own(in, o.current[sym_index<2>(p, q)], _mm512_sub_pd(all(0), vi), xx);
              add(in, data.current[sym_index<2>(p, q)], j,
                  _mm512_mul_pd(_mm512_sub_pd(all(0), vj), xx));
            }
            for (int q = 0; q < 2; ++q) {
              const V xx = _mm512_mul_pd(x0ij[p], xij[q]);
              add_own(in, o.start[p * 2 + q], _mm512_sub_pd(all(0), vi), xx);
              add(in, data.start[p * 2 + q], j, _mm512_mul_pd(_mm512_sub_pd(all(0), vj), xx));
            }
          }
        });
  }
};

// Pass 2 in lanes: the pair springs into the accelerations.
struct HourglassForceLanes {
  using V = hourglass_lanes::V;
  HourglassForcePair<2> d;
  CubicSpline<2>::FactorScales scales;

  explicit HourglassForceLanes(const HourglassForcePair<2>& pair)
      : d(pair), scales(pair.kernel.factor_scales()) {}

  struct Own {
    V deformation[4], x0[2], acceleration[2], mass, rho, stiffness;
    Index material;
    bool takes_part;
  };
  Own own(Index i) const {
    using hourglass_lanes::all;
    Own o;
    for (int k = 0; k < 4; ++k)
      o.deformation[k] = all(d.deformation[k][i]);
    for (int p = 0; p < 2; ++p) {
      o.x0[p] = all(d.x0[p][i]);
      o.acceleration[p] = all(0);
    }
    o.mass = all(d.mass[i]);
    o.rho = all(d.rho[i]);
    o.stiffness = all(d.stiffness[i]);
    o.material = d.material[i];
    o.takes_part = d.stiffness[i] != 0;
    return o;
  }
  void flush(const Own& o, Index i) const {
    for (int p = 0; p < 2; ++p)
      d.acceleration[p][i] += _mm512_reduce_add_pd(o.acceleration[p]);
  }

  [[gnu::always_inline]] std::size_t candidates(Own& o, Index i, const PositionView<2>& pos,
                                                Index j_begin, Index j_end, Real r2max) const {
    using namespace hourglass_lanes;
    if (!o.takes_part) return 0;
    const HourglassForcePair<2> data = d;
    return each_eight(
        i, pos, j_begin, j_end, r2max, data.material,
        [&](Index j, const EightCandidates& c, __mmask8 in) {
          in = _mm512_mask_cmp_pd_mask(in, load(in, data.stiffness, j), all(0), _CMP_NEQ_OQ);
          if (in == 0) return;
          const V f = lane_gradient_factor(scales, in, c.r2);
          const V xij[2] = {c.dx, c.dy};
          const V x0ij[2] = {_mm512_sub_pd(o.x0[0], load(in, data.x0[0], j)),
                             _mm512_sub_pd(o.x0[1], load(in, data.x0[1], j))};
          const V r02 = _mm512_fmadd_pd(x0ij[0], x0ij[0], _mm512_mul_pd(x0ij[1], x0ij[1]));
          V normal = all(0);  // eps_ij . x_ij
          for (int p = 0; p < 2; ++p) {
            const V f0 = _mm512_add_pd(o.deformation[p * 2], load(in, data.deformation[p * 2], j));
            const V f1 =
                _mm512_add_pd(o.deformation[p * 2 + 1], load(in, data.deformation[p * 2 + 1], j));
            const V predicted = _mm512_fmadd_pd(f0, x0ij[0], _mm512_mul_pd(f1, x0ij[1]));
            normal = _mm512_fmadd_pd(_mm512_fnmadd_pd(all(0.5), predicted, xij[p]), xij[p], normal);
          }
          const V denominator = _mm512_mul_pd(_mm512_mul_pd(r02, o.rho), load(in, data.rho, j));
          const V spring = _mm512_maskz_div_pd(
              in, _mm512_mul_pd(_mm512_mul_pd(_mm512_sub_pd(all(0), o.stiffness), f), normal),
              denominator);
          const V mass_j = load(in, data.mass, j);
          for (int p = 0; p < 2; ++p) {
            const V push = _mm512_mul_pd(spring, xij[p]);
            add_own(in, o.acceleration[p], _mm512_sub_pd(all(0), mass_j), push);
            add(in, data.acceleration[p], j, _mm512_mul_pd(o.mass, push));
          }
        });
  }
};

}  // namespace iksph

#endif

namespace iksph {
// The lane functors where the build has them; D = 3 and builds without AVX-512 take the
// batched pairs (Simulation::in_lanes_or_pairs never names these there).
#if IKSPH_HOURGLASS_LANES
template <int D>
using HourglassMomentLanesOf = std::conditional_t<D == 2, HourglassMomentLanes, void>;
template <int D>
using HourglassForceLanesOf = std::conditional_t<D == 2, HourglassForceLanes, void>;
#else
template <int D>
using HourglassMomentLanesOf = void;
template <int D>
using HourglassForceLanesOf = void;
#endif
}  // namespace iksph
