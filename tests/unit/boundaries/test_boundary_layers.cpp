// The helpers that lay stress and fixed layers around a body: around a box they tile both
// shells exactly (every lattice site of the shell once, none inside the body); around a
// polygon they take the lattice sites of the band and no others.
#include <catch2/catch.hpp>

#include <set>

#include "engine/boundaries/boundary_layers.hpp"
#include "engine/scene/scene_bodies.hpp"
#include "engine/scene/scene_parser.hpp"

using namespace iksph;

namespace {

template <int D>
std::set<std::vector<long>> sites(const ParticleStore<D>& store, Real dx) {
  std::set<std::vector<long>> out;
  for (Index i = 0; i < store.size(); ++i) {
    std::vector<long> key;
    for (int d = 0; d < D; ++d)
      key.push_back(std::lround(store.position_of(i)[d] / dx * 2));
    out.insert(key);
  }
  return out;
}

template <int D>
void check_box_shells(const Box<D>& body, Real dx, int stress_layers, int fixed_layers) {
  ParticleStore<D> layers, stress_expected, fixed_expected;
  Index stress_count = 0, fixed_count = 0;
  for (const auto& layer : layers_around_box<D>(body, dx, stress_layers, fixed_layers)) {
    const Index n = fill_box(layers, layer.box, dx, FillSpec<D>{0, layer.role, 1000});
    (layer.role == Role::stress_boundary ? stress_count : fixed_count) += n;
  }
  // The shells by brute force: lattice sites of the grown boxes that lie outside the inner one.
  auto grown = [&](int n) {
    Box<D> b = body;
    b.lower.array() -= n * dx;
    b.upper.array() += n * dx;
    return b;
  };
  const Box<D> stress_box = grown(stress_layers), outer_box = grown(stress_layers + fixed_layers);
  auto outside = [](const Box<D>& b) { return [b](const Vec<D>& x) { return !b.contains(x); }; };
  fill_box_if(stress_expected, stress_box, dx, FillSpec<D>{}, outside(body));
  fill_box_if(fixed_expected, outer_box, dx, FillSpec<D>{}, outside(stress_box));
  REQUIRE(stress_count == stress_expected.size());
  REQUIRE(fixed_count == fixed_expected.size());
  auto all = sites(stress_expected, dx);
  for (const auto& s : sites(fixed_expected, dx))
    all.insert(s);
  // No site twice (the set would be smaller) and exactly the shells' sites.
  REQUIRE(static_cast<Index>(sites(layers, dx).size()) == layers.size());
  REQUIRE(sites(layers, dx) == all);
}

}  // namespace

TEST_CASE("layers around a box tile the stress and fixed shells exactly", "[boundaries]") {
  check_box_shells<2>(Box<2>{Vec<2>(0, 0), Vec<2>(1, 0.6)}, 0.1, 5, 1);
  check_box_shells<2>(Box<2>{Vec<2>(-0.3, 0.2), Vec<2>(0.4, 0.5)}, 0.05, 5, 2);
  check_box_shells<3>(Box<3>{Vec<3>(0, 0, 0), Vec<3>(0.4, 0.3, 0.2)}, 0.1, 5, 1);
}

TEST_CASE("a band around a polygon takes the lattice sites at its distance only", "[boundaries]") {
  const std::vector<Vec<2>> triangle{Vec<2>(0, 0), Vec<2>(1, 0), Vec<2>(0.3, 0.8)};
  const Real dx = 0.02;
  ParticleStore<2> stress, fixed;
  fill_band_around_polygon(stress, triangle, Vec<2>::Zero(), dx, 0, 5 * dx,
                           FillSpec<2>{0, Role::stress_boundary, 1000});
  fill_band_around_polygon(fixed, triangle, Vec<2>::Zero(), dx, 5 * dx, 6 * dx,
                           FillSpec<2>{0, Role::fixed, 1000});
  for (Index i = 0; i < stress.size(); ++i) {
    const Vec<2> x = stress.position_of(i);
    REQUIRE_FALSE(inside_polygon(triangle, x));
    REQUIRE(distance_to_polygon(triangle, x) <= 5 * dx);
  }
  for (Index i = 0; i < fixed.size(); ++i)
    REQUIRE(distance_to_polygon(triangle, fixed.position_of(i)) > 5 * dx);
  // The band's area is perimeter t + pi t^2 (an outer offset of a convex polygon); a lattice
  // count matches it to a few sites per unit of perimeter: 3 % here.
  const Real perimeter = 1 + (Vec<2>(1, 0) - Vec<2>(0.3, 0.8)).norm() + Vec<2>(0.3, 0.8).norm();
  const Real t = 5 * dx;
  const Real expected = (perimeter * t + M_PI * t * t) / (dx * dx);
  CHECK(std::abs(stress.size() - expected) < 0.03 * expected);
}

TEST_CASE("a body's surround lays the layers as bodies of their own", "[boundaries][scene]") {
  const std::string scene = R"(
[scene]
name = "s"
spacing = 0.01
domain = { lower = [-0.1, -0.1], upper = [1.1, 1.1] }
effects = ["stress_boundary"]
[[materials]]
name = "rock"
density = 2500.0
youngs_modulus = 1e10
poisson_ratio = 0.25
[[bodies]]
name = "plate"
material = "rock"
box = { lower = [0.0, 0.0], upper = [1.0, 1.0] }
surround = { stress_layers = 5, fixed_layers = 1, pressure = 1e6 }
[[stages]]
name = "load"
steps = 1
)";
  const Scene parsed = parse_scene_text(scene, "s.toml");
  // The parsed scene is what the file says; the layers are laid when it is built.
  REQUIRE(parsed.bodies.size() == 1);
  REQUIRE(parsed.bodies[0].surround.has_value());
  Scene s = parsed;
  s.bodies = expanded_bodies(parsed);
  REQUIRE(s.bodies.size() == 9);
  // Bottom, then top, then left, then right; stress, then fixed (as cases/crack_plate.toml was
  // written by hand before, which it reproduces bit for bit).
  CHECK(s.bodies[1].name == "plate: stress bottom");
  CHECK(s.bodies[1].box.lower == std::vector<double>{-0.05, -0.05});
  CHECK(s.bodies[1].box.upper == std::vector<double>{1.05, 0.0});
  CHECK(s.bodies[2].name == "plate: fixed bottom");
  CHECK(s.bodies[2].role == Role::fixed);
  CHECK(s.bodies[6].name == "plate: fixed left");
  CHECK(s.bodies[6].box.lower == std::vector<double>{-0.06, -0.05});
  CHECK(s.bodies[6].box.upper == std::vector<double>{-0.05, 1.05});
  CHECK(s.bodies[1].stress->pressure == 1e6);
  // Too close to the domain's edge: refused at the surround key.
  std::string tight = scene;
  tight.replace(tight.find("lower = [-0.1, -0.1]"), 20, "lower = [-0.03, -0.1]");
  REQUIRE_THROWS_WITH(
      parse_scene_text(tight, "s.toml"),
      Catch::Contains("bodies[0].surround") && Catch::Contains("reach outside the scene's domain"));
}
