// A factor of safety's arithmetic (apps/iksph/strength_reduction.hpp): the reduced strength as
// overrides a run reads back, and the search over trials judged stood or failed, against an
// oracle whose factor is known.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "apps/iksph/strength_reduction.hpp"
#include "engine/core/error.hpp"
#include "engine/scene/scene_parser.hpp"

using namespace iksph;
using iksph::app::FactorSearch;
using iksph::app::strength_overrides;

namespace {

const char* kScene = R"([scene]
name = "slope"
spacing = 0.5
domain = { lower = [-1.0, -1.0], upper = [11.0, 6.0] }
effects = ["gravity"]

[[materials]]
name = "soil"
model = "mohr_coulomb"
density = 2000.0
youngs_modulus = 1e8
poisson_ratio = 0.3
cohesion = 1e4
friction_angle = 20.0
dilatancy_angle = 10.0
tensile_strength = 5e3

[[materials]]
name = "rock"
density = 2600.0
youngs_modulus = 1e9
poisson_ratio = 0.25

[[bodies]]
name = "slope"
material = "soil"
box = { lower = [0.0, 0.0], upper = [10.0, 5.0] }

[[stages]]
name = "stand"
steps = 1
)";

// Runs a search against a soil that fails above `factor`, `jobs` trials at a time; returns
// how many rounds it took.
int search(FactorSearch& s, double factor, int jobs) {
  int rounds = 0;
  for (auto batch = s.next(jobs); !batch.empty() && rounds < 100; batch = s.next(jobs), ++rounds)
    for (double f : batch)
      s.record(f, f > factor);
  return rounds;  // a search that does not narrow stops at 100 rounds, and fails the checks
}

}  // namespace

TEST_CASE("strength reduction divides c, tan phi, tan psi and the tensile strength by F",
          "[unit][app][safety]") {
  const Scene scene = parse_scene_text(kScene, "slope.toml");
  const auto sets = strength_overrides(scene, 2.0, {});
  REQUIRE(sets.size() == 4);  // the soil's four strengths; the rock is elastic
  // Read back as a run reads them, with the scene's own parser.
  const Scene reduced = parse_scene_text(kScene, "slope.toml", sets);
  const Material& soil = reduced.materials[0];
  CHECK(soil.parameter("cohesion") == Approx(5e3));
  CHECK(std::tan(soil.parameter("friction_angle") * M_PI / 180) ==
        Approx(std::tan(20 * M_PI / 180) / 2).epsilon(1e-12));
  CHECK(std::tan(soil.parameter("dilatancy_angle") * M_PI / 180) ==
        Approx(std::tan(10 * M_PI / 180) / 2).epsilon(1e-12));
  CHECK(soil.parameter("tensile_strength") == Approx(2.5e3));
  // F = 1 leaves the strength as it is.
  const Scene same = parse_scene_text(kScene, "slope.toml", strength_overrides(scene, 1.0, {}));
  CHECK(same.materials[0].parameter("friction_angle") == Approx(20.0).epsilon(1e-14));
}

TEST_CASE("strength reduction refuses what it cannot reduce", "[unit][app][safety]") {
  const Scene scene = parse_scene_text(kScene, "slope.toml");
  CHECK_THROWS_WITH(strength_overrides(scene, 1.5, {"rock"}),
                    Catch::Contains("'rock' has model 'linear'"));
  CHECK_THROWS_WITH(strength_overrides(scene, 1.5, {"clay"}), Catch::Contains("not in the scene"));
  CHECK_THROWS_AS(strength_overrides(scene, 0.0, {}), InputError);
  Scene elastic = scene;
  elastic.materials[0].model = "linear";
  CHECK_THROWS_WITH(strength_overrides(elastic, 1.5, {}), Catch::Contains("no plastic material"));
}

TEST_CASE("the factor search brackets the failure to its tolerance, in fewer rounds with jobs",
          "[unit][app][safety]") {
  FactorSearch one(0.5, 3.0, 0.01);
  const int rounds_one = search(one, 1.38, 1);
  CHECK(one.done());
  CHECK(one.stood() <= 1.38);
  CHECK(one.failed() > 1.38);
  CHECK(one.failed() - one.stood() <= 0.01 * one.stood());
  CHECK(one.estimate() == Approx(1.38).epsilon(0.01));
  FactorSearch two(0.5, 3.0, 0.01);
  const int rounds_two = search(two, 1.38, 2);
  CHECK(two.done());
  CHECK(two.estimate() == Approx(1.38).epsilon(0.01));
  // Bisection halves the bracket per round; two trials at a time cut it in three.
  CHECK(rounds_two < rounds_one);
  CHECK(one.inconsistent() == 0);
}

TEST_CASE("a range that does not bracket failure is named", "[unit][app][safety]") {
  FactorSearch low_fails(1.5, 3.0, 0.01);
  search(low_fails, 1.38, 2);
  REQUIRE(low_fails.problem());
  CHECK_THAT(*low_fails.problem(), Catch::Contains("fails already at the range's low end"));
  CHECK(low_fails.next(2).empty());
  FactorSearch high_stands(0.5, 1.2, 0.01);
  search(high_stands, 1.38, 1);
  REQUIRE(high_stands.problem());
  CHECK_THAT(*high_stands.problem(), Catch::Contains("stands at the range's high end"));
  CHECK_THROWS_AS(FactorSearch(2.0, 1.0, 0.01), InputError);
}

TEST_CASE("a resumed search goes on from the trials already judged", "[unit][app][safety]") {
  FactorSearch first(0.5, 3.0, 0.01);
  for (int k = 0; k < 3; ++k)
    for (double f : first.next(1))
      first.record(f, f > 1.38);
  FactorSearch resumed(0.5, 3.0, 0.01);
  for (const auto& t : first.trials())
    resumed.record(t.factor, t.failed);
  CHECK(resumed.next(1) == first.next(1));
}

TEST_CASE("strength reduction divides a softening soil's residual strength by F too",
          "[unit][app][safety]") {
  std::string text = kScene;
  const std::string at = "tensile_strength = 5e3\n";
  text.replace(text.find(at), at.size(),
               at + "residual_cohesion = 2e3\nresidual_friction_angle = 12.0\n"
                    "softening_strain = 0.05\n");
  const Scene scene = parse_scene_text(text, "slope.toml");
  const auto sets = strength_overrides(scene, 2.0, {});
  REQUIRE(sets.size() == 6);
  const Scene reduced = parse_scene_text(text, "slope.toml", sets);
  const Material& soil = reduced.materials[0];
  CHECK(soil.parameter("residual_cohesion") == Approx(1e3));
  CHECK(std::tan(soil.parameter("residual_friction_angle") * M_PI / 180) ==
        Approx(std::tan(12 * M_PI / 180) / 2).epsilon(1e-12));
  CHECK(soil.parameter("softening_strain") == 0.05);  // a strain, not a strength
}
