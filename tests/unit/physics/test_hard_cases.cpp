// Hard cases: the tensile instability with and without artificial stress, a body of two
// materials whose stiffness differs a hundredfold, and the step's fault checks (overlapping
// particles, a non-finite value).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "engine/core/error.hpp"
#include "engine/physics/gradient_correction/gradient_correction.hpp"
#include "tests/support/bodies.hpp"

using namespace iksph;

namespace {

constexpr Real kDx = 0.01;

// A 20 x 20 block held in uniform hydrostatic tension (density 5 % below rho0, p = -42 kPa)
// by three fixed layers all round, with velocities perturbed by 1 mm/s.
Simulation<2> block_in_tension(bool artificial_stress, Real overlap_fraction = 0) {
  const int n = 20;
  const Real side = n * kDx, frame = 3 * kDx;
  ParticleStore<2> store;
  fill_box(store, Box<2>{Vec<2>::Zero(), Vec<2>::Constant(side)}, kDx,
           FillSpec<2>{0, Role::solid, 1000});
  const Index solid_end = store.size();
  fill_box_if(store, Box<2>{Vec<2>::Constant(-frame), Vec<2>::Constant(side + frame)}, kDx,
              FillSpec<2>{0, Role::fixed, 1000}, [side](const Vec<2>& x) {
                return (x.array() < 0).any() || (x.array() > side).any();
              });
  std::mt19937 rng(3);
  std::uniform_real_distribution<Real> u(-1e-3, 1e-3);
  for (Index i = 0; i < store.size(); ++i) {
    store.real(Field::density)[i] = 950;
    if (i < solid_end)
      for (int d = 0; d < 2; ++d)
        store.real(Field::velocity, d)[i] = u(rng);
  }
  PhysicsParameters<2> p;
  p.dx = kDx;
  p.checks.overlap_fraction = overlap_fraction;
  EffectSet effects{Effect::viscosity};
  if (artificial_stress) effects.on(Effect::artificial_stress);
  return Simulation<2>(std::move(store), {test::soft_solid()}, effects, p);
}

// Smallest distance from a moving particle to any other, in units of dx.
Real closest_pair(const Simulation<2>& sim) {
  const auto& s = sim.particles();
  Real closest = 1e9;
  for (Index i = 0; i < s.size(); ++i) {
    if (s.integer(Field::role)[i] == static_cast<Index>(Role::fixed)) continue;
    for (Index j = 0; j < s.size(); ++j)
      if (j != i) closest = std::min(closest, (s.position_of(i) - s.position_of(j)).norm());
  }
  return closest / kDx;
}

}  // namespace

TEST_CASE("artificial stress keeps a body in tension from clumping", "[physics][hard]") {
  Simulation<2> plain = block_in_tension(false);
  Simulation<2> guarded = block_in_tension(true);
  for (int s = 0; s < 1500; ++s) {
    plain.step();
    guarded.step();
  }
  const Real plain_gap = closest_pair(plain), guarded_gap = closest_pair(guarded);
  INFO("closest pair without artificial stress " << plain_gap << " dx, with it " << guarded_gap
                                                 << " dx");
  // Measured 0.05 dx without (particles pair up: the tensile instability) and 0.87 dx with it.
  CHECK(plain_gap < 0.3);
  CHECK(guarded_gap > 0.7);
}

TEST_CASE("the overlap check stops the clumping body with a diagnosis", "[physics][hard][fault]") {
  // The same clumping body with the default check (pairs closer than 0.05 h): the run stops
  // with the two particles named, long before 1500 steps; the guarded body never trips it.
  Simulation<2> plain = block_in_tension(false, FaultChecks{}.overlap_fraction);
  Simulation<2> guarded = block_in_tension(true, FaultChecks{}.overlap_fraction);
  std::string fault;
  try {
    for (int s = 0; s < 1500; ++s)
      plain.step();
  } catch (const NumericalFault& e) {
    fault = e.what();
  }
  REQUIRE_THAT(fault, Catch::Matches("step [0-9]+: particles [0-9]+ and [0-9]+ overlap: .*"));
  INFO("the plain body tripped at step " << plain.steps());
  CHECK(plain.steps() < 1500);
  for (int s = 0; s < 1500; ++s)
    guarded.step();
}

TEST_CASE("a hundredfold stiffness contrast runs 5000 steps with bounded energy",
          "[physics][hard]") {
  // A soft block beside a stiff one (a wall), sheared: the time step follows the stiff one.
  Material soft = test::soft_solid();
  Material stiff = soft;
  stiff.name = "wall";
  stiff.youngs_modulus = 100 * soft.youngs_modulus;
  ParticleStore<2> store;
  fill_box(store, Box<2>{Vec<2>(0, 0), Vec<2>(0.2, 0.1)}, kDx, FillSpec<2>{0, Role::solid, 1000});
  fill_box(store, Box<2>{Vec<2>(0.2, 0), Vec<2>(0.24, 0.1)}, kDx, FillSpec<2>{1, Role::wall, 1000});
  for (Index i = 0; i < store.size(); ++i)
    store.real(Field::velocity, 1)[i] = 0.05 * std::sin(M_PI * store.position_of(i)[0] / 0.24);
  PhysicsParameters<2> p;
  p.dx = kDx;
  Simulation<2> sim(std::move(store), {soft, stiff}, {Effect::viscosity, Effect::artificial_stress},
                    p);
  const Real initial = sim.energies().kinetic;
  REQUIRE(initial > 0);
  REQUIRE(sim.allowed_time_step() <
          0.11 * 0.3 * sim.kernel().h() / ConstitutiveModel(soft).wave_speed());
  Real peak = 0, least = initial;
  for (int s = 0; s < 5000; ++s) {
    sim.step();
    peak = std::max(peak, sim.energies().kinetic);
    least = std::min(least, sim.energies().kinetic);
  }
  // No energy source: motion can only trade with elastic energy and be damped by viscosity,
  // so the kinetic energy never exceeds its start (5 % for the integrator's exchange error).
  INFO("peak kinetic energy " << peak << " J, least " << least << " J, initial " << initial
                              << " J");
  CHECK(peak <= 1.05 * initial);
  // The bound above also holds for a body that never moves or deforms. It must deform: of the
  // initial kinetic energy, 1 - (2/pi)^2 / (1/2) = 19 % is not in the centre of mass's motion
  // (the mean of the half sine is 2/pi of its peak), and that part shears the body, turns into
  // elastic energy within the first quarter period of its lowest mode (some 0.005 s of the
  // run's 0.05 s) and is damped by viscosity. A drop of 5 % leaves room for the modes'
  // phases.
  CHECK(least < 0.95 * initial);
}

TEST_CASE("the overlap check counts only particles that still interact", "[physics][fault]") {
  // Two particles of a block at 0.01 h from each other: a fault while either interacts; not
  // when both have failed (paper: each moves on at its velocity), nor under pairwise when one
  // has failed (it neither feels nor is felt).
  auto step_with = [](Coupling coupling, Real eta_a, Real eta_b) {
    ParticleStore<2> store = test::square(6, 0.01);
    store.real(Field::position, 0)[1] = store.real(Field::position, 0)[0] + 1.3e-4;
    store.real(Field::position, 1)[1] = store.real(Field::position, 1)[0];
    PhysicsParameters<2> p;
    p.dx = 0.01;
    p.coupling = coupling;
    p.checks.overlap_every = 1;
    Material m = test::soft_solid();
    m.model = "mark";
    m.set("cohesion", 1e9);  // nothing fails by itself here
    m.set("friction_angle", 30);
    Simulation<2> sim(std::move(store), {m}, {Effect::failure}, p);
    auto eta = sim.particles().real(Field::failure_mark);
    eta[0] = eta_a, eta[1] = eta_b;
    sim.step();
  };
  CHECK_THROWS_WITH(step_with(Coupling::paper, 1, 1), Catch::Contains("overlap"));
  CHECK_THROWS_WITH(step_with(Coupling::paper, 0, 1), Catch::Contains("overlap"));
  CHECK_NOTHROW(step_with(Coupling::paper, 0, 0));
  CHECK_THROWS_WITH(step_with(Coupling::pairwise, 1, 1), Catch::Contains("overlap"));
  CHECK_NOTHROW(step_with(Coupling::pairwise, 0, 1));
}

TEST_CASE("a non-finite value stops the step with the particle and the field named",
          "[physics][fault]") {
  // One particle's stress made NaN: the corrector's report of the step flags it, and the scan
  // that follows names the first non-finite value it finds (the particle itself or a neighbour
  // whose velocity took the NaN from the pair sums).
  PhysicsParameters<2> p;
  p.dx = 0.01;
  Simulation<2> sim(test::square(6, 0.01), {test::soft_solid()}, {}, p);
  sim.step();  // a clean step passes
  sim.particles().real(Field::deviatoric_stress, 2)[14] = std::numeric_limits<Real>::quiet_NaN();
  CHECK_THROWS_WITH(sim.step(), Catch::Matches("step 2: particle [0-9]+: [a-z_]+ component [0-9] "
                                               "is -?nan"));
}

// The corrected formulation's inverse moment (gradient_correction.hpp): a body's support gets
// M^-1, a straggler's the identity, so that a few-particle support cannot scale its stress
// into the pair force.
TEST_CASE("a depleted support's corrected force is not amplified", "[physics][hard]") {
  const auto inverse_of = [](const Mat<2>& moment) {
    std::array<std::vector<Real>, 3> columns;
    for (int p = 0; p < 2; ++p)
      for (int q = p; q < 2; ++q)
        columns[sym_index<2>(p, q)] = {moment(p, q)};
    invert_moment_for_force<2>({columns[0].data(), columns[1].data(), columns[2].data()}, 0);
    Mat<2> inverse;
    for (int p = 0; p < 2; ++p)
      for (int q = p; q < 2; ++q)
        inverse(p, q) = inverse(q, p) = columns[sym_index<2>(p, q)][0];
    return inverse;
  };
  // A free face's and a lattice corner's moments (h/dx 1.3): inverted exactly.
  const Mat<2> face = Vec<2>(0.773, 0.505).asDiagonal(), corner = Vec<2>(0.5, 0.274).asDiagonal();
  CHECK((inverse_of(face) * face - Mat<2>::Identity()).norm() < 1e-14);
  CHECK((inverse_of(corner) * corner - Mat<2>::Identity()).norm() < 1e-14);
  // Two neighbours (0.2 I): halfway between M^-1 = 5 I and I; one (0.05 I): the identity.
  CHECK((inverse_of(0.2 * Mat<2>::Identity()) - 3 * Mat<2>::Identity()).norm() < 1e-12);
  CHECK(inverse_of(0.05 * Mat<2>::Identity()) == Mat<2>::Identity());
}
