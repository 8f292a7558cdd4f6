// The rate pair terms (pair_terms.hpp) one pair at a time: the path of every build, and the
// only one for 3D, float, builds without AVX-512, the artificial stress and cracks
// (rate_terms.hpp picks the path).
#pragma once

#include <algorithm>
#include <array>

#include "engine/kernels/cubic_spline.hpp"
#include "engine/neighbours/pair_functor.hpp"
#include "engine/physics/pair_terms.hpp"

namespace iksph {

template <int D, class Terms>
struct RatePair {
  RatePairData<D> d;
  CubicSpline<D> kernel;

  using Own = PairOwn<D, Real>;

  // Particle j's side of one pair (pair_terms.hpp): plain loads and sums.
  struct Partner {
    const CubicSpline<D>& kernel;
    const RatePairData<D>& d;
    Index j;
    Real r;
    static Real splat(Real value) { return value; }
    static Real min_zero(Real value) { return std::min(value, Real(0)); }
    Real load(const Real* field) const { return field[j]; }
    void add(Real* field, Real value) const { field[j] += value; }
    static void add_own(Real& sum, Real f, Real value) { sum += f * value; }
    static void subtract_own(Real& sum, Real f, Real value) { sum -= f * value; }
    Real kernel_ratio() const { return kernel.value(r) * d.inv_w_dx; }
  };

  Own own(Index i) const { return pair_own<D, Terms, Real>(d, i, Partner::splat); }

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

  void operator()(Own& o, Index, const BatchedPair<D>& p) const {
    if (p.r2 == 0) return;  // coincident particles: no direction, no gradient
    Real xij[D];
    for (int k = 0; k < D; ++k)
      xij[k] = p.xij[k];
    add_pair_terms<D, Terms>(d, o, Partner{kernel, d, p.j, p.r}, xij, p.r2, p.gradient_factor);
  }
};

}  // namespace iksph
