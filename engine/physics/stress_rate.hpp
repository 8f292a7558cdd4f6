// The Jaumann rate of the deviatoric stress (DESIGN.md 1.3):
//   dtau/dt = 2 G (eps - tr(eps)/3 I) + tau W^T + W tau,  eps, W = (L +- L^T) / 2,
// in the deviatoric layout of tensor.hpp. In plane strain L has no out-of-plane row or column,
// so the rate has a closed form of a few products, which the step uses for every particle.
#pragma once

#include "engine/core/tensor.hpp"

namespace iksph {

template <int D>
void jaumann_stress_rate_general(const Mat<D>& l, const Real* tau, Real shear, Real* rate) {
  const Mat3 l3 = embed<D>(l);
  const Mat3 strain_rate = Real(0.5) * (l3 + l3.transpose());
  const Mat3 spin = Real(0.5) * (l3 - l3.transpose());
  const Mat3 t = deviatoric_matrix<D>(tau);
  const Mat3 r = 2 * shear * (strain_rate - strain_rate.trace() / 3 * Mat3::Identity()) +
                 t * spin.transpose() + spin * t;
  store_deviatoric<D>(r, rate);
}

template <int D>
void jaumann_stress_rate(const Mat<D>& l, const Real* tau, Real shear, Real* rate) {
  if constexpr (D == 2) {
    // tau = (xx, yy, xy, zz); the spin's one component w = W_xy.
    const Real w = Real(0.5) * (l(0, 1) - l(1, 0));
    const Real third_trace = (l(0, 0) + l(1, 1)) / 3;
    const Real g2 = 2 * shear;
    rate[0] = g2 * (l(0, 0) - third_trace) + 2 * w * tau[2];
    rate[1] = g2 * (l(1, 1) - third_trace) - 2 * w * tau[2];
    rate[2] = shear * (l(0, 1) + l(1, 0)) + w * (tau[1] - tau[0]);
    rate[3] = -g2 * third_trace;
  } else {
    jaumann_stress_rate_general<D>(l, tau, shear, rate);
  }
}

}  // namespace iksph
