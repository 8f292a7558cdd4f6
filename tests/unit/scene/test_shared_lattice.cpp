// scene.lattice: "shared" lays every body on one lattice anchored at the origin, so bodies
// whose sides are not whole multiples of dx meet without a seam; where they are, it lays the
// very sites of the per-body lattice (the source's), bit for bit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/scene/scene_build.hpp"
#include "engine/scene/scene_parser.hpp"

using namespace iksph;

namespace {

// Two bodies side by side along x, meeting at x = `seam`, 0.6 m high, at dx = 0.3 m.
std::string two_bodies(const std::string& lattice, double seam, double right_width = 1.0) {
  char text[1024];
  std::snprintf(text, sizeof text, R"([scene]
name = "l"
spacing = 0.3
lattice = "%s"
domain = { lower = [-1.0, -1.0], upper = [4.0, 2.0] }

[[materials]]
name = "soil"
density = 1800.0
youngs_modulus = 2e7
poisson_ratio = 0.3

[[bodies]]
name = "left"
material = "soil"
box = { lower = [0.0, 0.0], upper = [%.17g, 0.6] }

[[bodies]]
name = "right"
material = "soil"
box = { lower = [%.17g, 0.0], upper = [%.17g, 0.6] }

[[stages]]
name = "s"
steps = 1
)",
                lattice.c_str(), seam, seam, seam + right_width);
  return text;
}

// The x of the particles in the row nearest y = 0.15.
std::set<double> first_row(const ParticleStore<2>& store) {
  std::set<double> x;
  for (Index i = 0; i < store.size(); ++i)
    if (std::abs(store.position_of(i)[1] - 0.15) < 1e-9) x.insert(store.position_of(i)[0]);
  return x;
}

Real largest_gap(const std::set<double>& x) {
  Real gap = 0;
  for (auto a = x.begin(), b = std::next(a); b != x.end(); ++a, ++b)
    gap = std::max(gap, *b - *a);
  return gap;
}

}  // namespace

TEST_CASE("a shared lattice meets across a seam that is not a whole number of dx",
          "[unit][scene]") {
  // 1.0 m is 3.33 dx: the per-body lattice lays 3 columns from each body's corner, 0.4 m
  // (1.33 dx) apart across the seam; the shared one lays the sites (m + 1/2) dx, 0.3 m apart
  // everywhere: columns at 0.15 .. 0.75 for the left body and 1.05 .. 1.95 for the right.
  const auto per_body = build_particles<2>(parse_scene_text(two_bodies("bodies", 1.0), "l.toml"));
  CHECK(per_body.size() == 12);
  CHECK(largest_gap(first_row(per_body)) == Approx(0.4).epsilon(1e-12));
  const auto shared = build_particles<2>(parse_scene_text(two_bodies("shared", 1.0), "l.toml"));
  const auto row = first_row(shared);
  CHECK(row.size() == 7);
  CHECK(largest_gap(row) == Approx(0.3).epsilon(1e-12));
  CHECK(*row.begin() == Approx(0.15));
  CHECK(*row.rbegin() == Approx(1.95));
  // Every particle on a site, and the left body's on its side of the seam.
  for (Index i = 0; i < shared.size(); ++i)
    for (int d = 0; d < 2; ++d) {
      const Real m = shared.position_of(i)[d] / 0.3 - 0.5;
      CHECK(std::abs(m - std::round(m)) < 1e-9);
    }
  CHECK(shared.size() == 14);
}

TEST_CASE("a shared lattice lays the per-body lattice's sites where the boxes are whole dx",
          "[unit][scene]") {
  // The source's walled pit at its dx = 0.5 m: every box side is a multiple of dx.
  const std::string pit = IKSPH_SOURCE_DIR "/cases/pit_walls.toml";
  const auto per_body = build_particles<2>(parse_scene_file(pit));
  const auto shared = build_particles<2>(parse_scene_file(pit, {"scene.lattice=\"shared\""}));
  REQUIRE(shared.size() == per_body.size());
  for (int d = 0; d < 2; ++d) {
    const auto a = shared.real(Field::position, d), b = per_body.real(Field::position, d);
    CHECK(std::equal(a.begin(), a.end(), b.begin()));
  }
}

TEST_CASE("a body that holds no site of the shared lattice is refused", "[unit][scene]") {
  // A right body from 1.0 to 1.1 m holds the site at 1.05 m; one from 1.1 to 1.3 m holds
  // none (the sites are at 1.05 and 1.35 m).
  REQUIRE_NOTHROW(parse_scene_text(two_bodies("shared", 1.0, 0.1), "l.toml"));
  REQUIRE_THROWS_WITH(parse_scene_text(two_bodies("shared", 1.1, 0.2), "l.toml"),
                      Catch::Contains("'right' holds no site of the shared lattice"));
  // The per-body lattice gives it a column from its own corner.
  REQUIRE_NOTHROW(parse_scene_text(two_bodies("bodies", 1.1, 0.2), "l.toml"));
}
