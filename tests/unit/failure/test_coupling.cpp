// How the failure mark enters the sums: `pairwise` conserves momentum exactly, `paper` makes
// every rate of a failed particle exactly zero while its neighbours still feel its stress.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "engine/failure/failure_criterion.hpp"
#include "tests/support/bodies.hpp"

using namespace iksph;

namespace {

// A vibrating free square with every fifth particle already failed.
Simulation<2> partly_failed(Coupling coupling, bool gravity) {
  const Real dx = 0.01;
  ParticleStore<2> store = test::square(12, dx);
  store.enable(Field::failure_mark);
  for (Index i = 0; i < store.size(); ++i) {
    const Vec<2> x = store.position_of(i);
    store.real(Field::velocity, 0)[i] = 0.05 * std::sin(M_PI * x[1] / 0.12);
    store.real(Field::velocity, 1)[i] = 0.03 * std::cos(M_PI * x[0] / 0.12);
    store.real(Field::failure_mark)[i] = i % 5 == 0 ? 0 : 1;
  }
  PhysicsParameters<2> p;
  p.dx = dx;
  p.coupling = coupling;
  p.gravity = Vec<2>(0, -9.81);
  EffectSet effects{Effect::viscosity, Effect::failure};
  if (gravity) effects.on(Effect::gravity);
  return Simulation<2>(std::move(store), {test::soft_solid()}, effects, p);
}

}  // namespace

TEST_CASE("pairwise coupling conserves linear momentum", "[failure][coupling]") {
  Simulation<2> sim = partly_failed(Coupling::pairwise, false);
  const Vec<2> p0 = sim.linear_momentum();
  Real scale = 0;
  const auto& s = sim.particles();
  for (Index i = 0; i < s.size(); ++i)
    scale += s.real(Field::mass)[i] *
             std::hypot(s.real(Field::velocity, 0)[i], s.real(Field::velocity, 1)[i]);
  for (int k = 0; k < 500; ++k)
    sim.step();
  CHECK((sim.linear_momentum() - p0).norm() < 1e-12 * scale);
}

TEST_CASE("paper coupling freezes a failed particle", "[failure][coupling]") {
  Simulation<2> sim = partly_failed(Coupling::paper, true);
  const auto& s = sim.particles();
  // Velocity and stress of the failed particles, by id, before a step.
  std::map<Index, std::pair<Vec<2>, Real>> before;
  auto record = [&](std::map<Index, std::pair<Vec<2>, Real>>& out) {
    for (Index i = 0; i < s.size(); ++i)
      if (s.real(Field::failure_mark)[i] == 0)
        out[s.integer(Field::id)[i]] = {
            Vec<2>(s.real(Field::velocity, 0)[i], s.real(Field::velocity, 1)[i]),
            s.real(Field::deviatoric_stress, 2)[i]};
  };
  for (int k = 0; k < 20; ++k)
    sim.step();
  record(before);
  REQUIRE(before.size() >= 29);
  for (int k = 0; k < 20; ++k)
    sim.step();
  std::map<Index, std::pair<Vec<2>, Real>> after;
  record(after);
  for (const auto& [id, state] : before) {
    INFO("particle " << id);
    // Exactly: no rate at all, not even gravity (the source's eq. 12 has no body force).
    REQUIRE(after.at(id).first == state.first);
    REQUIRE(after.at(id).second == state.second);
  }
  for (Index i = 0; i < s.size(); ++i)
    if (s.real(Field::failure_mark)[i] == 0) {
      REQUIRE(s.real(Field::acceleration, 0)[i] == 0);
      REQUIRE(s.real(Field::density_rate)[i] == 0);
    }
  // The intact particles still move under the failed ones' frozen stress: momentum is not
  // conserved with this coupling (the rates of one side of each failed pair are missing).
}

TEST_CASE("failure is irreversible and records mode and step", "[failure]") {
  // A body in hydrostatic tension (density 1 % below rho0: p = -8.3 kPa) of a material
  // whose tensile strength is 1 kPa: every particle fails in tension at the first check.
  const Real dx = 0.01;
  ParticleStore<2> store = test::square(8, dx);
  for (Index i = 0; i < store.size(); ++i)
    store.real(Field::density)[i] = 990;  // tension
  Material weak = test::soft_solid();
  weak.model = "mark";
  weak.set("tensile_strength", 1e3);  // p = -8.3 kPa exceeds it at once
  weak.set("cohesion", 1e9);
  PhysicsParameters<2> p;
  p.dx = dx;
  Simulation<2> sim(std::move(store), {weak}, {Effect::failure, Effect::viscosity}, p);
  sim.step();
  const auto& s = sim.particles();
  Index failed = 0;
  for (Index i = 0; i < s.size(); ++i)
    if (s.real(Field::failure_mark)[i] == 0) {
      ++failed;
      CHECK(s.integer(Field::failure_mode)[i] == static_cast<Index>(FailureMode::tension));
      CHECK(s.integer(Field::failure_step)[i] == 1);  // the step at whose end it failed
    }
  CHECK(failed == s.size());
  for (int k = 0; k < 50; ++k)
    sim.step();
  for (Index i = 0; i < s.size(); ++i)
    CHECK(s.real(Field::failure_mark)[i] == 0);
}
