// Elastic waves against 1D wave theory (DESIGN.md 1.3-1.4): front speeds in a laterally
// confined bar (uniaxial strain) and in a thin plane-strain strip with free sides, and the
// reflections at a fixed and a free end.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/bodies.hpp"
#include "tests/support/probes.hpp"

using namespace iksph;

namespace {

constexpr Real kDx = 0.01;

struct BarSpec {
  Real length = 1.0;
  // 30 rows: the rows within 2h of a free face have a truncated support and are softer; with
  // 10 rows they slowed the centre line by 4 %, with 30 by 0.2 %.
  int width_particles = 30;
  bool confined = true;     // rollers: v_y = 0 on every particle (uniaxial strain)
  bool wall_left = false;   // three fixed layers beyond x = 0
  bool wall_right = false;  // three fixed layers beyond x = length
};

Simulation<2> make_bar(const BarSpec& spec, auto initial_vx) {
  ParticleStore<2> store;
  const Real width = spec.width_particles * kDx;
  const Material m = test::soft_solid();
  fill_box(store, Box<2>{Vec<2>(0, 0), Vec<2>(spec.length, width)}, kDx,
           FillSpec<2>{0, Role::solid, m.density});
  if (spec.wall_left)
    fill_box(store, Box<2>{Vec<2>(-3 * kDx, 0), Vec<2>(0, width)}, kDx,
             FillSpec<2>{0, Role::fixed, m.density});
  if (spec.wall_right)
    fill_box(store, Box<2>{Vec<2>(spec.length, 0), Vec<2>(spec.length + 3 * kDx, width)}, kDx,
             FillSpec<2>{0, Role::fixed, m.density});
  if (spec.confined) {
    store.enable(Field::fixed_axes);
    for (Index& axes : store.integer(Field::fixed_axes))
      axes = 0b10;
  }
  for (Index i = 0; i < store.size(); ++i)
    if (store.integer(Field::role)[i] == static_cast<Index>(Role::solid))
      store.real(Field::velocity, 0)[i] = initial_vx(store.position_of(i)[0]);
  PhysicsParameters<2> p;
  p.dx = kDx;
  p.modules.set(kViscosityAlpha, 0.5);
  p.modules.set(kViscosityBeta, 0);
  return Simulation<2>(std::move(store), {m}, {Effect::viscosity}, p);
}

Index centre_particle(const Simulation<2>& sim, Real x, int width_particles) {
  const Real y = (width_particles / 2 + 0.5) * kDx;
  const auto& s = sim.particles();
  for (Index i = 0; i < s.size(); ++i)
    if ((s.position_of(i) - Vec<2>(x, y)).norm() < 0.6 * kDx) return s.integer(Field::id)[i];
  return -1;
}

// Speed of a step front: the bar runs into a fixed wall at -v0; the material behind the
// front is at rest, so v_x rises through -v0/2 as the front passes a station.
Real front_speed(const BarSpec& spec, Real x1, Real x2) {
  const Real v0 = 0.1;
  Simulation<2> sim = make_bar(spec, [v0](Real) { return -v0; });
  const Index id1 = centre_particle(sim, x1, spec.width_particles);
  const Index id2 = centre_particle(sim, x2, spec.width_particles);
  REQUIRE(id1 >= 0);
  REQUIRE(id2 >= 0);
  test::Crossing c1{-v0 / 2, true}, c2{-v0 / 2, true};
  while (std::isnan(c2.time) && sim.steps() < 5000) {
    sim.step();
    const auto v = sim.particles().real(Field::velocity, 0);
    c1.sample(sim.time(), v[test::index_of_id(sim.particles(), id1)]);
    c2.sample(sim.time(), v[test::index_of_id(sim.particles(), id2)]);
  }
  REQUIRE_FALSE(std::isnan(c2.time));
  return (x2 - x1) / (c2.time - c1.time);
}

}  // namespace

TEST_CASE("a laterally confined bar carries the P wave", "[verification][waves]") {
  const Material m = test::soft_solid();
  const Real expected =
      std::sqrt((ConstitutiveModel(m).bulk_modulus() + 4 * m.shear_modulus() / 3) / m.density);
  BarSpec spec;
  spec.wall_left = true;
  const Real c = front_speed(spec, 0.3, 0.7);
  INFO("front speed " << c << " m/s, P-wave speed " << expected << " m/s");
  // 3 %: the bound; the half-amplitude point of a front smeared over a few h moves at
  // the wave speed once the smearing has settled, which it has by the first station.
  CHECK(std::abs(c / expected - 1) < 0.03);
}

TEST_CASE("a thin plane-strain strip with free sides carries the plate wave",
          "[verification][waves]") {
  const Material m = test::soft_solid();
  const Real nu = m.poisson_ratio;
  const Real expected = std::sqrt(m.youngs_modulus / ((1 - nu * nu) * m.density));
  BarSpec spec;
  // Thin against the distance run (4 m / 0.16 m), thick enough in particles (16) that the
  // truncated supports at the faces do not soften it: 2 % slow, from 4.7 % with 8 rows.
  spec.length = 4.0;
  spec.width_particles = 16;
  spec.confined = false;
  spec.wall_left = true;
  const Real c = front_speed(spec, 1.6, 3.2);
  INFO("front speed " << c << " m/s, plate-wave speed " << expected << " m/s");
  // 3 % as above; the P-wave speed is 11 % higher, so the bound tells the two apart.
  CHECK(std::abs(c / expected - 1) < 0.03);
}

namespace {

struct Reflection {
  Real incident;   // peak compression of the incident pulse at mid-bar (negative)
  Real reflected;  // peak of the same sign as the reflected pulse, at the probe
};

// A striker: the first 0.2 m move at v0 towards +x, which launches a compressive pulse of
// amplitude rho c v0 / 2 and length 0.4 m. The probe column reads sigma_xx, averaged.
Reflection striker(bool fixed_end, Real probe_x) {
  const Real v0 = 0.1;
  BarSpec spec;
  spec.wall_right = fixed_end;
  Simulation<2> sim = make_bar(spec, [v0](Real x) { return x < 0.2 ? v0 : 0; });
  const auto mid = test::column_ids(sim, 0.505);
  const auto probe = test::column_ids(sim, probe_x);
  const Real c = sim.models()[0].wave_speed();
  Reflection r{0, 0};
  while (sim.time() < 1.75 / c) {
    sim.step();
    const Real ct = c * sim.time();
    if (ct < 0.8) r.incident = std::min(r.incident, test::mean_over(sim, mid, test::sigma_xx<2>));
    const Real s = test::mean_over(sim, probe, test::sigma_xx<2>);
    if (fixed_end && ct > 0.7 && ct < 1.3) r.reflected = std::min(r.reflected, s);
    if (!fixed_end && ct > 1.25) r.reflected = std::max(r.reflected, s);
  }
  return r;
}

}  // namespace

TEST_CASE("a fixed end doubles the stress, a free end reflects compression as tension",
          "[verification][waves]") {
  const Material m = test::soft_solid();
  const Real theory = m.density * ConstitutiveModel(m).wave_speed() * 0.1 / 2;
  SECTION("fixed end") {
    const Reflection r = striker(true, 0.995);
    INFO("incident " << r.incident << " Pa (theory " << -theory << "), at the wall " << r.reflected
                     << " Pa");
    CHECK(std::abs(r.incident / -theory - 1) < 0.10);
    // 10 % (the bound): the peaks overshoot the plateau by about 6 % where the pulse's
    // sharp edges ring; measured 1.06 x theory incident and 2.12 x incident at the wall.
    CHECK(std::abs(r.reflected / r.incident - 2) < 0.2);
  }
  SECTION("free end") {
    const Reflection r = striker(false, 0.505);
    INFO("incident " << r.incident << " Pa, reflected " << r.reflected << " Pa");
    CHECK(std::abs(r.incident / -theory - 1) < 0.10);
    CHECK(r.reflected > 0);  // tension
    CHECK(std::abs(r.reflected / -r.incident - 1) < 0.10);
  }
}
