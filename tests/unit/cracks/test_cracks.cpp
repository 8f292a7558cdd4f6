// Cracks: no pair interacts across one; pairs beside it, beyond its tips, and with a particle
// exactly on its line or tip, do.
#include <catch2/catch.hpp>

#include "engine/cracks/crack_filter.hpp"
#include "engine/neighbours/brute_force.hpp"
#include "tests/support/bodies.hpp"
#include "tests/support/particle_sets.hpp"

using namespace iksph;

TEST_CASE("a crack cuts exactly the pairs that cross it", "[cracks]") {
  const Crack c{Vec<2>(0, 0), Vec<2>(1, 1)};
  CHECK(cuts(c, Vec<2>(0.2, 0.6), Vec<2>(0.6, 0.2)));        // across the middle
  CHECK_FALSE(cuts(c, Vec<2>(0.2, 0.6), Vec<2>(0.1, 0.9)));  // both on one side
  CHECK_FALSE(cuts(c, Vec<2>(1.2, 1.6), Vec<2>(1.6, 1.2)));  // across the line beyond the tip
  CHECK(cuts(c, Vec<2>(0.9, 1.1), Vec<2>(1.1, 0.9)));        // through the tip itself
  CHECK_FALSE(cuts(c, Vec<2>(0.5, 0.5), Vec<2>(0.9, 0.1)));  // a particle on the crack line
  CHECK_FALSE(cuts(c, Vec<2>(1.0, 1.0), Vec<2>(1.2, 0.8)));  // a particle on the tip
}

TEST_CASE("the filtered pair loop drops the crossing pairs and keeps the rest", "[cracks]") {
  // A 45 degree crack through a jittered lattice: the kept pairs are those of the brute force
  // that do not cross, no more, no fewer.
  ParticleStore<2> store = test::lattice<2>(20, 0.05, 0.2, 5);
  const std::vector<Crack> cracks{{Vec<2>(0.3, 0.3), Vec<2>(0.65, 0.65)}};
  const Real radius = 0.13;
  const PositionView<2> pos(store);
  std::vector<std::uint8_t> near(store.size());
  for (Index i = 0; i < store.size(); ++i)
    near[i] = distance_to_crack(cracks[0], pos[i]) < radius;
  std::size_t kept = 0, expected = 0, cut = 0;
  auto count = [&](Index, Index, const Vec<2>&, Real) { ++kept; };
  CrackFilter<decltype(count)> filter{count, &cracks, near.data(), pos.x[0], pos.x[1]};
  for_each_pair_brute_force(pos, radius, filter);
  for_each_pair_brute_force(pos, radius, [&](Index i, Index j, const Vec<2>&, Real) {
    if (cuts(cracks[0], pos[i], pos[j]))
      ++cut;
    else
      ++expected;
  });
  CHECK(cut > 50);
  CHECK(kept == expected);
}

TEST_CASE("a crack through a whole body separates its halves", "[cracks]") {
  // A vertical crack from below to above the square at x = 0.05: the left half moves, the
  // right half must not feel it at all.
  ParticleStore<2> store = test::square(10, 0.01);
  for (Index i = 0; i < store.size(); ++i)
    if (store.position_of(i)[0] < 0.05) store.real(Field::velocity, 0)[i] = 0.1;
  PhysicsParameters<2> p;
  p.dx = 0.01;
  Simulation<2> sim(std::move(store), {test::soft_solid()},
                    {Effect::viscosity, Effect::cracks, Effect::gradient_correction}, p);
  sim.set_cracks({{Vec<2>(0.05, -0.05), Vec<2>(0.05, 0.15)}});
  for (int k = 0; k < 30; ++k)
    sim.step();
  const auto& s = sim.particles();
  for (Index i = 0; i < s.size(); ++i)
    if (s.real(Field::initial_position, 0)[i] > 0.05) {
      REQUIRE(s.real(Field::velocity, 0)[i] == 0);
      REQUIRE(s.real(Field::velocity, 1)[i] == 0);
    }
}

TEST_CASE("a 3D crack, a planar convex polygon, cuts exactly the pairs that cross it", "[cracks]") {
  // The unit square in the plane z = 0.5.
  const CrackPolygon c = make_crack_polygon(
      {Vec<3>(0, 0, 0.5), Vec<3>(1, 0, 0.5), Vec<3>(1, 1, 0.5), Vec<3>(0, 1, 0.5)});
  CHECK(cuts(c, Vec<3>(0.5, 0.5, 0.4), Vec<3>(0.6, 0.4, 0.6)));         // through the middle
  CHECK_FALSE(cuts(c, Vec<3>(0.5, 0.5, 0.4), Vec<3>(0.5, 0.6, 0.45)));  // both below
  CHECK_FALSE(cuts(c, Vec<3>(1.2, 0.5, 0.4), Vec<3>(1.2, 0.5, 0.6)));   // beside the edge
  CHECK(cuts(c, Vec<3>(1.0, 0.5, 0.4), Vec<3>(1.0, 0.5, 0.6)));         // through an edge
  CHECK(cuts(c, Vec<3>(1.0, 1.0, 0.4), Vec<3>(1.0, 1.0, 0.6)));         // through a vertex
  CHECK_FALSE(cuts(c, Vec<3>(0.5, 0.5, 0.5), Vec<3>(0.5, 0.5, 0.6)));   // one in the plane
  CHECK(distance_to_crack(c, Vec<3>(0.5, 0.5, 0.8)) == Approx(0.3));
  CHECK(distance_to_crack(c, Vec<3>(1.3, 0.5, 0.9)) == Approx(0.5));
  CHECK_THROWS_WITH(make_crack_polygon({Vec<3>(0, 0, 0), Vec<3>(1, 0, 0), Vec<3>(2, 0, 0)}),
                    Catch::Contains("no area"));
  CHECK_THROWS_WITH(
      make_crack_polygon({Vec<3>(0, 0, 0), Vec<3>(1, 0, 0), Vec<3>(1, 1, 0.2), Vec<3>(0, 1, 0)}),
      Catch::Contains("not in one plane"));
  CHECK_THROWS_WITH(make_crack_polygon({Vec<3>(0, 0, 0), Vec<3>(1, 0, 0), Vec<3>(0.5, 0.2, 0),
                                        Vec<3>(1, 1, 0), Vec<3>(0, 1, 0)}),
                    Catch::Contains("not convex"));
}

TEST_CASE("a 3D crack through a whole body separates its halves", "[cracks]") {
  // A cube of 6^3 particles cut at x = 0.03 by a square larger than the cube: the left half
  // moves, the right half must not feel it at all; without the crack it does.
  auto right_half_speed = [](bool cracked) {
    const Real dx = 0.01;
    ParticleStore<3> store;
    fill_box(store, Box<3>{Vec<3>::Zero(), Vec<3>::Constant(0.06)}, dx,
             FillSpec<3>{0, Role::solid, test::soft_solid().density});
    for (Index i = 0; i < store.size(); ++i)
      if (store.position_of(i)[0] < 0.03) store.real(Field::velocity, 0)[i] = -0.1;
    PhysicsParameters<3> p;
    p.dx = dx;
    Simulation<3> sim(std::move(store), {test::soft_solid()}, {Effect::viscosity, Effect::cracks},
                      p);
    if (cracked)
      sim.set_cracks({make_crack_polygon({Vec<3>(0.03, -0.1, -0.1), Vec<3>(0.03, 0.2, -0.1),
                                          Vec<3>(0.03, 0.2, 0.2), Vec<3>(0.03, -0.1, 0.2)})});
    for (int k = 0; k < 20; ++k)
      sim.step();
    const auto& s = sim.particles();
    Real fastest = 0;
    for (Index i = 0; i < s.size(); ++i)
      if (s.real(Field::initial_position, 0)[i] > 0.03)
        for (int d = 0; d < 3; ++d)
          fastest = std::max(fastest, std::abs(s.real(Field::velocity, d)[i]));
    return fastest;
  };
  REQUIRE(right_half_speed(true) == 0);
  REQUIRE(right_half_speed(false) > 1e-3);
}
