// A free elastic body: the pair form conserves linear momentum exactly and, with the energy
// equation, kinetic + internal energy up to the integrator's error.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/bodies.hpp"

using namespace iksph;

namespace {

// A body spinning and shearing: v = omega x r + a sin(pi y / L) e_x.
Simulation<2> vibrating_square(const Material& material, EffectSet effects) {
  const Real dx = 0.01;
  const int n = 12;
  ParticleStore<2> store = test::square(n, dx);
  const Real length = n * dx;
  for (Index i = 0; i < store.size(); ++i) {
    const Vec<2> x = store.position_of(i) - Vec<2>::Constant(length / 2);
    store.real(Field::velocity, 0)[i] = -0.2 * x[1] + 0.05 * std::sin(M_PI * x[1] / length);
    store.real(Field::velocity, 1)[i] = 0.2 * x[0];
  }
  PhysicsParameters<2> parameters;
  parameters.dx = dx;
  return Simulation<2>(std::move(store), {material}, effects, parameters);
}

}  // namespace

TEST_CASE("linear momentum of a free body is conserved to round-off", "[physics][conservation]") {
  Simulation<2> sim = vibrating_square(test::soft_solid(), {Effect::viscosity});
  const Vec<2> p0 = sim.linear_momentum();
  Real scale = 0;  // sum m |v|: the size of the terms whose cancellation we check
  const auto m = sim.particles().real(Field::mass);
  for (Index i = 0; i < sim.particles().size(); ++i)
    scale += m[i] * std::hypot(sim.particles().real(Field::velocity, 0)[i],
                               sim.particles().real(Field::velocity, 1)[i]);
  for (int s = 0; s < 1000; ++s)
    sim.step();
  // Every pair adds equal and opposite momentum; 1000 steps of round-off on ~2e3 terms.
  CHECK((sim.linear_momentum() - p0).norm() < 1e-12 * scale);
}

TEST_CASE("angular momentum with central pair forces drifts only by the integrator's error",
          "[physics][conservation]") {
  // Not round-off, for two reasons written down in DESIGN-level notes (cases/README.md):
  // the solid pair force m_i m_j (S_i + S_j) g_ij, g_ij along x_ij, carries a torque
  // x_ij x (S x_ij) wherever a particle's neighbourhood is not isotropic (free surfaces), and
  // the mid-point predictor-corrector is second order but not symmetric. With an isotropic
  // stress (G ~ 0) only the second remains: O(dt^2) per step.
  Material fluid_like = test::gruneisen_solid();
  fluid_like.youngs_modulus = 1e-9;
  fluid_like.set("gamma", 0);
  Simulation<2> fluid = vibrating_square(fluid_like, {Effect::viscosity});
  const Real l0 = fluid.angular_momentum()[0];
  for (int s = 0; s < 1000; ++s)
    fluid.step();
  const Real drift = std::abs(fluid.angular_momentum()[0] - l0) / std::abs(l0);
  INFO("relative drift " << drift);
  // Measured 1.3e-7; an off-centre force term would show at 1e-2 and more.
  CHECK(drift < 1e-6);
}

TEST_CASE("kinetic + internal energy is conserved with mie_gruneisen", "[physics][conservation]") {
  // Viscosity keeps the free surface's tensile instability from pumping energy in, and is
  // itself conservative: what it takes from motion it gives to internal energy.
  Simulation<2> sim = vibrating_square(test::gruneisen_solid(), {Effect::viscosity});
  REQUIRE(sim.effects().has(Effect::energy));  // implied by the equation of state
  const Real e0 = sim.energies().total();
  Real worst = 0;
  for (int s = 0; s < 2000; ++s) {
    sim.step();
    worst = std::max(worst, std::abs(sim.energies().total() - e0));
  }
  // The semi-discrete sums conserve it exactly; leap-frog's O(dt^2) error stays far below 1 %.
  INFO("largest drift " << worst / e0);
  CHECK(worst < 0.01 * e0);
}
