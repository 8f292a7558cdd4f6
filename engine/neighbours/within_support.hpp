// The distance test of the batched traversal (pair_loop.hpp): of a range of candidates j,
// keep those within the support of particle i, in order. The candidates come from whole
// neighbouring cells, so most of them lie outside the support and the test runs several
// times for each pair kept; done one candidate at a time it is a visible share of the pair
// phase (perf/RESULTS.md). With AVX-512 (2D, double) it tests eight at once and packs the
// kept ones with one compress instruction per array into a register, stored whole (hence the
// slack: the compress-to-memory form is slow on some cores). Both forms compute r^2 as
// dx^2 + dy^2 (two products, one sum, no fused multiply-add) and keep the same candidates in
// the same order, so the results are the same to the bit
// (tests/unit/neighbours/test_pair_loop.cpp). The scalar form is Eigen's squaredNorm, which
// rounds that way when Eigen vectorises the 2-vector (one packet product, one horizontal
// sum); without Eigen's vectorisation GCC may fuse it, so the vector form is then not used.
#pragma once

#include <type_traits>

#include "engine/core/types.hpp"
#include "engine/particles/views.hpp"

#if defined(__AVX512F__) && !defined(IKSPH_SINGLE_PRECISION)
#include <immintrin.h>
#define IKSPH_EIGHT_CANDIDATES 1  // eight_candidates() below
#else
#define IKSPH_EIGHT_CANDIDATES 0
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(EIGEN_VECTORIZE) && \
    !defined(IKSPH_SINGLE_PRECISION)
#define IKSPH_WITHIN_SUPPORT_AVX512 1
#else
#define IKSPH_WITHIN_SUPPORT_AVX512 0
#endif

namespace iksph {

// How many entries past the kept ones append_within may write (whole vector stores): the
// caller's arrays need this much room beyond count + (j_end - j_begin).
inline constexpr Index kWithinSupportSlack = 8;

// Appends each j of [j_begin, j_end) with |x_i - x_j|^2 < r2max to partner and r2 from
// position `count` on; returns the new count.
template <int D>
Index append_within_scalar(const PositionView<D>& pos, const Vec<D>& xi, Index j_begin, Index j_end,
                           Real r2max, Index* __restrict partner, Real* __restrict r2_out,
                           Index count) {
  for (Index j = j_begin; j < j_end; ++j) {
    const Vec<D> xij = xi - pos[j];
    const Real r2 = xij.squaredNorm();
    if (r2 < r2max) {
      partner[count] = j;
      r2_out[count] = r2;
      ++count;
    }
  }
  return count;
}

#if IKSPH_EIGHT_CANDIDATES
// Eight candidates j .. j + 7 of particle i in 2D (the lanes past j_end masked off): their
// x_ij and r^2, and which lie within r2max. r^2 as the scalar form rounds it: each product
// rounded, then the sum (the rounding forms are never contracted into a fused multiply-add;
// the zero-masked ones because GCC 12 warns of the undefined inputs of the others). Shared by
// the gathering below and the pair terms in lanes (rate_pair_lanes.hpp), so that both keep
// the same pairs.
struct EightCandidates {
  __mmask8 valid, within;
  __m512d dx, dy, r2;
};

inline EightCandidates eight_candidates(const double* const (&x)[2], __m512d x0, __m512d y0,
                                        Index j, Index j_end, __m512d limit) {
  EightCandidates c;
  const Index left = j_end - j;
  c.valid = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1);
  c.dx = _mm512_sub_pd(x0, _mm512_maskz_loadu_pd(c.valid, x[0] + j));
  c.dy = _mm512_sub_pd(y0, _mm512_maskz_loadu_pd(c.valid, x[1] + j));
  constexpr int nearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
  c.r2 =
      _mm512_maskz_add_round_pd(c.valid, _mm512_maskz_mul_round_pd(c.valid, c.dx, c.dx, nearest),
                                _mm512_maskz_mul_round_pd(c.valid, c.dy, c.dy, nearest), nearest);
  c.within = _mm512_mask_cmp_pd_mask(c.valid, c.r2, limit, _CMP_LT_OQ);
  return c;
}

// The same in 3D, for the pair terms in lanes. r^2 = (dx^2 + dy^2) + dz^2 with each
// operation rounded; the scalar form (Eigen's 3-vector, which GCC may contract) can round
// it otherwise, so a candidate within an ulp of the support's radius may fall to one path
// and not the other. Such a pair adds nothing to first order (the kernel's gradient
// vanishes there as (2 - q)^2).
struct EightCandidates3 {
  __mmask8 valid, within;
  __m512d d[3], r2;
};

inline EightCandidates3 eight_candidates(const double* const (&x)[3], const __m512d (&xi)[3],
                                         Index j, Index j_end, __m512d limit) {
  EightCandidates3 c;
  const Index left = j_end - j;
  c.valid = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1);
  constexpr int nearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
  c.r2 = _mm512_setzero_pd();
  for (int k = 0; k < 3; ++k) {
    c.d[k] = _mm512_sub_pd(xi[k], _mm512_maskz_loadu_pd(c.valid, x[k] + j));
    c.r2 = _mm512_maskz_add_round_pd(
        c.valid, c.r2, _mm512_maskz_mul_round_pd(c.valid, c.d[k], c.d[k], nearest), nearest);
  }
  c.within = _mm512_mask_cmp_pd_mask(c.valid, c.r2, limit, _CMP_LT_OQ);
  return c;
}
#endif

#if IKSPH_WITHIN_SUPPORT_AVX512
// The same for 2D in double, eight candidates at a time; the tail is masked.
static_assert(sizeof(Index) == 4, "the index lanes are 32-bit");
inline Index append_within_avx512(const PositionView<2>& pos, const Vec<2>& xi, Index j_begin,
                                  Index j_end, double r2max, Index* __restrict partner,
                                  double* __restrict r2_out, Index count) {
  const __m512d x0 = _mm512_set1_pd(xi[0]), y0 = _mm512_set1_pd(xi[1]);
  const __m512d limit = _mm512_set1_pd(r2max);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const double* const x[2] = {pos.x[0], pos.x[1]};
  for (Index j = j_begin; j < j_end; j += 8) {
    const EightCandidates c = eight_candidates(x, x0, y0, j, j_end, limit);
    const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(j), lanes);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(partner + count),
                        _mm256_maskz_compress_epi32(c.within, index));
    _mm512_storeu_pd(r2_out + count, _mm512_maskz_compress_pd(c.within, c.r2));
    count += _mm_popcnt_u32(c.within);
  }
  return count;
}
#endif

template <int D>
Index append_within(const PositionView<D>& pos, const Vec<D>& xi, Index j_begin, Index j_end,
                    Real r2max, Index* __restrict partner, Real* __restrict r2_out, Index count) {
#if IKSPH_WITHIN_SUPPORT_AVX512
  if constexpr (D == 2 && std::is_same_v<Real, double>)
    return append_within_avx512(pos, xi, j_begin, j_end, r2max, partner, r2_out, count);
#endif
  return append_within_scalar<D>(pos, xi, j_begin, j_end, r2max, partner, r2_out, count);
}

}  // namespace iksph
