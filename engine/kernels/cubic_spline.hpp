// Cubic-spline (M4) kernel, DESIGN.md 1.2; the shape of the source's eq. (6) with the
// normalisation a_d it omits: a_1 = 1/h, a_2 = 15/(7 pi h^2), a_3 = 3/(2 pi h^3).
//   W(q) = a_d (2/3 - q^2 + q^3/2)  for 0 <= q < 1,   a_d (2 - q)^3 / 6  for 1 <= q < 2,
// q = r/h, support 2h. grad_i W_ij = x_ij * gradient_factor(r), with factor = (dW/dr) / r.
#pragma once

#include <cmath>
#include <numbers>

#include "engine/core/types.hpp"

namespace iksph {

template <int D>
class CubicSpline {
 public:
  explicit CubicSpline(Real h) : h_(h), inv_h_(1 / h), norm_(normalisation(h)) {}

  Real h() const { return h_; }
  Real support() const { return 2 * h_; }

  Real value(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1) return norm_ * (Real(2) / 3 - q * q + Real(0.5) * q * q * q);
    if (q < 2) {
      const Real t = 2 - q;
      return norm_ * t * t * t / 6;
    }
    return 0;
  }

  Real derivative(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1) return norm_ * inv_h_ * (-2 * q + Real(1.5) * q * q);
    if (q < 2) {
      const Real t = 2 - q;
      return -norm_ * inv_h_ * Real(0.5) * t * t;
    }
    return 0;
  }

  // (dW/dr) / r, finite as r -> 0 (the limit is -2 a_d / h^2); zero beyond the support.
  Real gradient_factor(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1) return norm_ * inv_h_ * inv_h_ * (-2 + Real(1.5) * q);
    if (q < 2) {
      const Real t = 2 - q;
      return -norm_ * inv_h_ * Real(0.5) * t * t / r;
    }
    return 0;
  }

  // gradient_factor(r) from r2 > 0, with r: 1/r is taken as r / r2, so that the square root
  // and the division run side by side rather than one after the other (a pair's cost is much
  // of this chain's latency).
  struct Distance {
    Real r, gradient_factor;
  };
  Distance from_squared(Real r2) const {
    const Real r = std::sqrt(r2);
    const Real inverse_r2 = 1 / r2;
    const Real q = r * inv_h_;
    if (q < 1) return {r, norm_ * inv_h_ * inv_h_ * (-2 + Real(1.5) * q)};
    if (q < 2) {
      const Real t = 2 - q;
      return {r, -norm_ * inv_h_ * Real(0.5) * t * t * (r * inverse_r2)};
    }
    return {r, 0};
  }

  // The constants of gradient_factor from r: 1/h, and the scales of its inner (q < 1) and
  // outer pieces, factor = near (-2 + 1.5 q) or far (2 - q)^2 / r.
  struct FactorScales {
    Real inv_h, near, far;
  };
  FactorScales factor_scales() const {
    return {inv_h_, norm_ * inv_h_ * inv_h_, -norm_ * inv_h_ * Real(0.5)};
  }

  // from_squared over n distances at once, in vector lanes: every lane works out both pieces
  // and keeps one, each in the scalar form's order of operations, so the results are the same
  // to the bit. Beyond the support the factor is not zero here; callers pass distances within.
  void from_squared(const Real* __restrict r2, Real* __restrict r, Real* __restrict factor,
                    Index n) const {
    const FactorScales scales = factor_scales();
    const Real inv_h = scales.inv_h, inner = scales.near, outer = scales.far;
#pragma omp simd
    for (Index k = 0; k < n; ++k) {
      const Real rk = std::sqrt(r2[k]);
      const Real inverse_r2 = 1 / r2[k];
      const Real q = rk * inv_h;
      const Real t = 2 - q;
      const Real near = inner * (-2 + Real(1.5) * q);
      const Real far = outer * t * t * (rk * inverse_r2);
      r[k] = rk;
      factor[k] = q < 1 ? near : far;
    }
  }

  static Real normalisation(Real h) {
    if constexpr (D == 1) return 1 / h;
    if constexpr (D == 2) return 15 / (7 * std::numbers::pi * h * h);
    return 3 / (2 * std::numbers::pi * h * h * h);
  }

 private:
  Real h_, inv_h_, norm_;
};

}  // namespace iksph
