// The balanced start ([geostatic] balance, Simulation::balance_in_place): the analytic
// geostatic stress does not balance the SPH sums near the boundaries and the free top, so a
// column started from it settles (issue #17: 44 mm in its first 2 s); relaxed in place first,
// it stays put.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/scene/scene_build.hpp"
#include "engine/scene/scene_parser.hpp"

using namespace iksph;

namespace {

// cases/soil_column.toml: the pit's soil column, 40 m x 70 m, surface at 70 m.
Simulation<2> soil_column() {
  return build_simulation<2>(parse_scene_file(IKSPH_SOURCE_DIR "/cases/soil_column.toml"));
}

// The largest distance any particle of the soil's top row (not the rollers') gets from where it was
// at the start, over `seconds` of damped motion.
Real surface_movement(Simulation<2>& sim, Real seconds) {
  const auto& s = sim.particles();
  std::vector<Index> top;
  std::vector<Vec<2>> start;
  for (Index i = 0; i < s.size(); ++i)
    if (const Vec<2> x = s.position_of(i);
        x[1] > 70 - sim.parameters().dx && x[0] > 0 && x[0] < 40) {
      top.push_back(s.integer(Field::id)[i]);
      start.push_back(s.position_of(i));
    }
  REQUIRE(top.size() == 80);  // 40 m / 0.5 m
  sim.parameters().damped = true;
  Real largest = 0;
  const Real end = sim.time() + seconds;
  while (sim.time() < end) {
    sim.step();
    if (sim.steps() % 10 != 0) continue;
    for (Index i = 0; i < s.size(); ++i) {
      const auto at = std::find(top.begin(), top.end(), s.integer(Field::id)[i]);
      if (at != top.end())
        largest = std::max(largest, (s.position_of(i) - start[at - top.begin()]).norm());
    }
  }
  return largest;
}

}  // namespace

TEST_CASE("balanced start: the geostatic column's surface stays put",
          "[verification][geostatic][balance]") {
  Simulation<2> plain = soil_column();
  const Real unbalanced = surface_movement(plain, 5);

  Simulation<2> balanced = soil_column();
  const auto relaxation = balanced.balance_in_place(1e-4, 40 / 3.0);
  REQUIRE(relaxation.converged);
  CHECK(balanced.time() == 0);
  CHECK(balanced.steps() == 0);
  // The particles are where the lattice put them: the relaxation moved no one.
  const auto& s = balanced.particles();
  Real moved = 0;
  for (Index i = 0; i < s.size(); ++i)
    moved = std::max(
        moved, std::hypot(s.real(Field::position, 0)[i] - s.real(Field::initial_position, 0)[i],
                          s.real(Field::position, 1)[i] - s.real(Field::initial_position, 1)[i]));
  CHECK(moved == 0);
  const Real after = surface_movement(balanced, 5);
  INFO("surface movement over 5 s: " << unbalanced * 1e3 << " mm from the analytic state, "
                                     << after * 1e3 << " mm after " << relaxation.steps
                                     << " steps (" << relaxation.time << " s) of relaxation");
  CHECK(unbalanced > 0.02);  // the issue measured 44 mm: the test can fail
  CHECK(after < 1e-3);       // the bound
}

TEST_CASE("balanced start needs damping and gravity", "[verification][balance]") {
  Simulation<2> sim = soil_column();
  sim.parameters().modules.set(kDampingRate, 0);
  CHECK_THROWS_WITH(sim.balance_in_place(1e-4, 10), Catch::Contains("physics.damping > 0"));
  sim.parameters().modules.set(kDampingRate, 3);
  sim.parameters().gravity = Vec<2>::Zero();
  CHECK_THROWS_WITH(sim.balance_in_place(1e-4, 10), Catch::Contains("physics.gravity is zero"));
}
