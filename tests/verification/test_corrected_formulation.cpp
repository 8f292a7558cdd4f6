// The corrected formulation (engine/physics/formulation.hpp, issue #17): Bonet & Lok's
// corrected gradients in a pair force that conserves linear and angular momentum, free faces
// and corners included. A free elastic plate spins; the pair forces of every step must add up
// to no force and no torque about any point, to round-off, and the plate's angular momentum
// over a revolution may drift only by what the time integrator does. The paper formulation
// beside it shows the torque its truncated supports exert (so the test can fail).
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/bodies.hpp"

using namespace iksph;

namespace {

constexpr Real kDx = 0.01;
constexpr int kSide = 12;
constexpr Real kOmega = 20;  // rad/s: centrifugal strain rho omega^2 L^2 / E ~ 1e-3

// A free square spinning about its centre, with a shear on top so that its stress is not
// isotropic from the first steps.
Simulation<2> spinning_plate(Formulation formulation) {
  ParticleStore<2> store = test::square(kSide, kDx);
  const Vec<2> centre = Vec<2>::Constant(kSide * kDx / 2);
  for (Index i = 0; i < store.size(); ++i) {
    const Vec<2> r = store.position_of(i) - centre;
    store.real(Field::velocity, 0)[i] = -kOmega * r[1] + 0.05 * std::sin(M_PI * r[1] / 0.12);
    store.real(Field::velocity, 1)[i] = kOmega * r[0];
  }
  PhysicsParameters<2> p;
  p.dx = kDx;
  p.formulation = formulation;
  return Simulation<2>(std::move(store), {test::soft_solid()}, {Effect::viscosity}, p);
}

struct PairTotals {
  Vec<2> force = Vec<2>::Zero();
  Real torque = 0;
  Real scale = 0;  // sum |x| |m a|: the size of the terms that must cancel
};

// The last step's pair forces m a (no body force, nothing held) and their torque about the
// origin, at the mid-step positions the pairs were evaluated at.
PairTotals pair_totals(const Simulation<2>& sim) {
  const auto& s = sim.particles();
  PairTotals t;
  for (Index i = 0; i < s.size(); ++i) {
    const Real m = s.real(Field::mass)[i];
    const Vec<2> f(m * s.real(Field::acceleration, 0)[i], m * s.real(Field::acceleration, 1)[i]);
    const Vec<2> x(s.real(Field::half_position, 0)[i], s.real(Field::half_position, 1)[i]);
    t.force += f;
    t.torque += x[0] * f[1] - x[1] * f[0];
    t.scale += x.norm() * f.norm();
  }
  return t;
}

}  // namespace

TEST_CASE("corrected formulation: the pair forces exert no net force and no torque",
          "[verification][corrected]") {
  Simulation<2> corrected = spinning_plate(Formulation::corrected);
  Simulation<2> paper = spinning_plate(Formulation::paper);
  REQUIRE(corrected.effects().has(Effect::gradient_correction));  // implied
  REQUIRE_FALSE(paper.effects().has(Effect::gradient_correction));
  Real worst_force = 0, worst_torque = 0, paper_torque = 0;
  for (int step = 0; step < 300; ++step) {
    corrected.step();
    paper.step();
    const PairTotals c = pair_totals(corrected), q = pair_totals(paper);
    worst_force = std::max(worst_force, c.force.norm() / c.scale * (kSide * kDx));
    worst_torque = std::max(worst_torque, std::abs(c.torque) / c.scale);
    paper_torque = std::max(paper_torque, std::abs(q.torque) / q.scale);
  }
  INFO("largest |sum m a| L / sum |x||m a| " << worst_force << ", |torque| / sum |x||m a| "
                                             << worst_torque << "; paper formulation's torque "
                                             << paper_torque);
  // Round-off of ~2000 pair terms a sum: some 1e-15 of their magnitudes; 1e-12 leaves room.
  CHECK(worst_force < 1e-12);
  CHECK(worst_torque < 1e-12);
  // The paper's pair force is off-centre at the free faces: a torque of a part in a thousand.
  CHECK(paper_torque > 1e-6);
}

TEST_CASE("corrected formulation: a spinning plate keeps its angular momentum over a turn",
          "[verification][corrected]") {
  const Real revolution = 2 * M_PI / kOmega;
  // |dL| / L after one revolution at the CFL number cfl.
  const auto drift_over_a_turn = [&](Formulation formulation, Real cfl) {
    Simulation<2> sim = spinning_plate(formulation);
    sim.parameters().time_step.cfl = cfl;
    const Real l0 = sim.angular_momentum()[0];
    while (sim.time() < revolution)
      sim.step();
    return std::abs(sim.angular_momentum()[0] - l0) / std::abs(l0);
  };
  const Real coarse = drift_over_a_turn(Formulation::corrected, 0.3);
  const Real fine = drift_over_a_turn(Formulation::corrected, 0.15);
  const Real paper = drift_over_a_turn(Formulation::paper, 0.3);
  INFO("|dL| / L over a turn, corrected: " << coarse << " (CFL 0.3), " << fine
                                           << " (CFL 0.15); paper " << paper);
  // The pair forces add no torque (above), so what is left is the predictor-corrector's,
  // second order: measured 2.10e-6 and 5.20e-7, a ratio of 4.04. A torque of the pair force
  // would not fall with dt. At half the default step the drift is below the 1e-6.
  CHECK(coarse / fine == Approx(4).margin(0.4));
  CHECK(fine < 1e-6);
  // The paper formulation's free-face torque turns the spin around within the revolution
  // (measured |dL| / L = 1.5).
  CHECK(paper > 0.1);
}
