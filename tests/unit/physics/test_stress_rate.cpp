// The plane-strain closed form of the Jaumann stress rate against the general 3 x 3 products
// it replaces in the step.
#include <catch2/catch.hpp>

#include <random>

#include "engine/physics/stress_rate.hpp"

using namespace iksph;

TEST_CASE("the plane-strain Jaumann rate equals the general 3 x 3 form", "[physics]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<Real> u(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    Mat<2> l;
    l << u(rng), u(rng), u(rng), u(rng);
    const Real tau[4] = {1e5 * u(rng), 1e5 * u(rng), 1e5 * u(rng), 1e5 * u(rng)};
    const Real shear = 1e7;
    Real closed[4], general[4];
    jaumann_stress_rate<2>(l, tau, shear, closed);
    jaumann_stress_rate_general<2>(l, tau, shear, general);
    // Both sum the same few products of numbers near 1e7 in a different order: agreement to
    // a few ulps of the largest term, 1e-15 relative to 1e7.
    for (int k = 0; k < 4; ++k)
      CHECK(closed[k] == Approx(general[k]).margin(1e-15 * 4e7));
  }
  // The spin alone rotates the stress: a pure rotation rate w turns tau_xy into tau_xx - tau_yy.
  Mat<2> spin;
  spin << 0, 1, -1, 0;  // w = W_xy = 1
  const Real tau[4] = {3, 1, 0, -4};
  Real rate[4];
  jaumann_stress_rate<2>(spin, tau, 1e7, rate);
  CHECK(rate[0] == 0);
  CHECK(rate[1] == 0);
  CHECK(rate[2] == -2);  // w (tau_yy - tau_xx)
  CHECK(rate[3] == 0);
}
