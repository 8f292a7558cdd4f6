// Scene files: a valid scene parses with its defaults; each kind of bad input is refused with
// file:line, the key and what is allowed.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/core/error.hpp"
#include "engine/scene/key_reference.hpp"
#include "engine/scene/scene_bodies.hpp"
#include "engine/scene/scene_build.hpp"
#include "engine/scene/scene_parser.hpp"
#include "engine/scene/scene_text.hpp"

using namespace iksph;

namespace {

const std::string kValid = R"(
[scene]
name = "t"
spacing = 0.1
domain = { lower = [0.0, 0.0], upper = [1.0, 1.0] }
effects = ["gravity", "failure"]

[[materials]]
name = "soil"
model = "mark"
density = 1800.0
youngs_modulus = 2e7
poisson_ratio = 0.3
cohesion = 1e4
friction_angle = 30.0

[[bodies]]
name = "block"
material = "soil"
box = { lower = [0.0, 0.0], upper = [1.0, 0.5] }

[physics]
gravity = [0.0, -9.81]

[[stages]]
name = "one"
steps = 10
)";

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

void require_refused(const std::string& text, const std::string& expected_part,
                     const std::vector<std::string>& overrides = {}) {
  INFO("expected a message containing: " << expected_part);
  REQUIRE_THROWS_WITH(parse_scene_text(text, "x.toml", overrides),
                      Catch::Contains(expected_part) && Catch::StartsWith("x.toml"));
}

}  // namespace

TEST_CASE("a valid scene parses with defaults filled in", "[scene]") {
  const Scene s = parse_scene_text(kValid, "x.toml");
  CHECK(s.dimension == 2);
  CHECK(s.smoothing_ratio == 1.3);
  CHECK(s.materials[0].model == "mark");
  CHECK(s.materials[0].parameter("friction_angle") == 30.0);
  CHECK(s.materials[0].parameter("cohesion") == 1e4);
  CHECK(std::isnan(s.materials[0].parameter("tensile_strength")));  // absent: never fails
  CHECK(s.bodies[0].material_index == 0);
  CHECK(s.effects.has(Effect::gravity));
  CHECK(s.time_step.cfl == 0.3);
  CHECK(estimated_particle_count(s) == 50);
  // The resolved scene parses back to the same scene.
  const Scene again = parse_scene_text(resolved_scene_toml(s), "resolved.toml");
  CHECK(resolved_scene_toml(again) == resolved_scene_toml(s));
}

TEST_CASE("overrides from the command line replace values by dotted key", "[scene]") {
  const Scene s = parse_scene_text(
      kValid, "x.toml",
      {"materials.soil.youngs_modulus=3e7", "physics.coupling=pairwise", "scene.spacing=0.05"});
  CHECK(s.materials[0].youngs_modulus == 3e7);
  CHECK(s.coupling == Coupling::pairwise);
  CHECK(estimated_particle_count(s) == 200);
  REQUIRE_THROWS_WITH(parse_scene_text(kValid, "x.toml", {"walls.stiffness_ratio=20"}),
                      Catch::Contains("no key 'walls.stiffness_ratio'"));
  REQUIRE_THROWS_WITH(parse_scene_text(kValid, "x.toml", {"scene.spacing"}),
                      Catch::Contains("KEY=VALUE"));
}

TEST_CASE("bad scenes are refused with file:line and the key", "[scene]") {
  require_refused("", "missing required table [scene]");
  require_refused("this is = = not toml", "not valid TOML");
  require_refused(replaced("spacing = 0.1", "spacing = 0.1\nspacnig = 2"),
                  "unknown key 'scene.spacnig'");
  require_refused(replaced("spacing = 0.1", "spacing = \"fine\""),
                  "scene.spacing = 'fine': expected a number");
  require_refused(replaced("name = \"t\"\n", ""), "missing required key 'scene.name'");
  require_refused(replaced("spacing = 0.1", "spacing = -0.1"), "scene.spacing = -0.1: must be > 0");
  require_refused(replaced("spacing = 0.1", "spacing = 0.1\nsmoothing_ratio = 3.5"), "in (1, 3)");
  require_refused(replaced("poisson_ratio = 0.3", "poisson_ratio = 0.5"),
                  "materials[0].poisson_ratio = 0.5: must be in (-1, 0.5)");
  require_refused(replaced("youngs_modulus = 2e7", "youngs_modulus = 0"), "must be > 0 (Pa)");
  require_refused(replaced("density = 1800.0", "density = -1.0"), "materials[0].density");
  require_refused(replaced("cohesion = 1e4", "cohesion = -5.0"), "materials[0].cohesion");
  require_refused(replaced("friction_angle = 30.0", "friction_angle = 90.0"), "in [0, 90)");
  require_refused(replaced("youngs_modulus = 2e7", "youngs_modulus = nan"), "finite");
  require_refused(replaced("youngs_modulus = 2e7", "youngs_modulus = inf"), "finite");
  require_refused(replaced("upper = [1.0, 0.5]", "upper = [1.5, 0.5]"),
                  "outside the scene's domain");
  require_refused(replaced("material = \"soil\"", "material = \"clay\""), "names no material");
  require_refused(replaced("effects = [\"gravity\", \"failure\"]", "effects = [\"gravitation\"]"),
                  "unknown effect 'gravitation'; valid: gravity");
  require_refused(kValid +
                      "\n[[bodies]]\nname = \"b\"\nmaterial = \"soil\"\nbox = { lower = [0.5, "
                      "0.4], upper = [0.9, 0.9] }\n",
                  "overlaps body 'block'");
  require_refused(replaced("steps = 10", "steps = 10\ntime = 1.0"), "exactly one of");
  require_refused(replaced("spacing = 0.1", "spacing = 1e-7"), "more than this machine");
  require_refused(replaced("gravity = [0.0, -9.81]", "gravity = [0.0]"), "physics.gravity");
}

TEST_CASE("an error names the line of the offending key", "[scene]") {
  // poisson_ratio is on line 13 of kValid (the raw string starts with a newline).
  REQUIRE_THROWS_WITH(
      parse_scene_text(replaced("poisson_ratio = 0.3", "poisson_ratio = 0.7"), "x.toml"),
      Catch::StartsWith("x.toml:13: materials[0].poisson_ratio = 0.7:"));
}

TEST_CASE("non-ASCII text is allowed in comments and one-line strings only", "[scene]") {
  // UTF-8 for "Böschung" and "µm": a user's own words in names and comments are fine.
  const std::string o_umlaut = "\xc3\xb6", micro = "\xc2\xb5";
  const Scene named = parse_scene_text(
      replaced("name = \"block\"", "name = \"B" + o_umlaut + "schung\"  # " + micro + "m"),
      "x.toml");
  REQUIRE(named.bodies[0].name == "B" + o_umlaut + "schung");
  // A literal string keeps its backslashes and quotes as well as its non-ASCII text.
  const Scene literal =
      parse_scene_text(replaced("name = \"block\"", "name = 'B" + o_umlaut + "\\\"x'"), "x.toml");
  REQUIRE(literal.bodies[0].name == "B" + o_umlaut + "\\\"x");
  // A byte-order mark, as some editors write, is not part of the scene.
  REQUIRE_NOTHROW(parse_scene_text("\xef\xbb\xbf" + kValid, "x.toml"));
  // Elsewhere (a unit after a number, a bare key) it is refused on its line (line 4: spacing).
  REQUIRE_THROWS_WITH(
      parse_scene_text(replaced("spacing = 0.1", "spacing = 0.1 " + micro + "m"), "x.toml"),
      "x.toml:4: a non-ASCII character outside a comment or a one-line string");
  // A quote inside a bare value does not open a string (toml++ reads it as part of the value).
  require_refused(replaced("spacing = 0.1", "spacing = 0.1x\"" + micro + "\""), "non-ASCII");
  require_refused(replaced("spacing = 0.1", "spacing = \"\"\"" + micro + "\"\"\""), "non-ASCII");
  require_refused(replaced("spacing = 0.1", "spacing = 0.1 # \xff"), "not UTF-8");
  require_refused(replaced("spacing = 0.1", "spacing = \"\xc3\""), "not UTF-8");
  require_refused(replaced("name = \"block\"", "name = \"\\" + o_umlaut + "\""),
                  "not a TOML escape");
}

TEST_CASE("what toml++ is handed is ASCII, line for line, whatever the text", "[scene]") {
  const std::string feff_neighbour = "\xef\xba\xbf";  // U+FEBF: undefined in toml++'s test
  // A quote after '[' inside a bare value: we take it for a string, toml++ does not.
  const std::string text = "a = 2x[\"p" + feff_neighbour + "\n# " + feff_neighbour + "\n";
  const std::string ascii = ascii_scene_text(text, "x.toml");
  REQUIRE(ascii == "a = 2x[\"p\\uFEBF\n# ?\n");
  REQUIRE_THROWS_WITH(parse_scene_text(text, "x.toml"),
                      Catch::StartsWith("x.toml:1: not valid TOML"));
}

TEST_CASE("a 3D crack is a planar convex polygon", "[scene][cracks]") {
  const std::string scene = R"(
[scene]
name = "c"
dimension = 3
spacing = 0.1
domain = { lower = [0.0, 0.0, 0.0], upper = [1.0, 1.0, 1.0] }
effects = ["cracks"]
[[materials]]
name = "rock"
density = 2500.0
youngs_modulus = 1e10
poisson_ratio = 0.25
[[bodies]]
name = "block"
material = "rock"
box = { lower = [0.0, 0.0, 0.0], upper = [1.0, 1.0, 1.0] }
[[cracks]]
polygon = [[0.5, 0.2, 0.2], [0.5, 0.8, 0.2], [0.5, 0.8, 0.8], [0.5, 0.2, 0.8]]
[[stages]]
name = "one"
steps = 1
)";
  const Scene s = parse_scene_text(scene, "c.toml");
  REQUIRE(s.cracks.size() == 1);
  REQUIRE(s.cracks[0].size() == 4);
  const Scene again = parse_scene_text(resolved_scene_toml(s), "resolved.toml");
  REQUIRE(again.cracks == s.cracks);
  std::string bent = scene;
  bent.replace(bent.find("[0.5, 0.8, 0.8]"), 15, "[0.6, 0.8, 0.8]");
  REQUIRE_THROWS_WITH(
      parse_scene_text(bent, "c.toml"),
      Catch::StartsWith("c.toml:18: cracks[0].polygon") && Catch::Contains("not in one plane"));
}

TEST_CASE("excavation parts are checked against the domain, the stages and the particles",
          "[scene][excavation]") {
  const std::string part = R"(
[[excavation]]
name = "part1"
polygon = [[0.0, 0.3], [0.4, 0.3], [0.4, 0.5], [0.0, 0.5]]
)";
  const std::string base = replaced("effects = [\"gravity\", \"failure\"]",
                                    "effects = [\"gravity\", \"failure\", \"excavation\"]");
  const Scene s = parse_scene_text(base + part, "x.toml");
  REQUIRE(s.excavation.size() == 1);
  REQUIRE(s.excavation[0].polygon.size() == 4);
  // Stages name parts that exist.
  std::string staged = base;
  staged.replace(staged.find("steps = 10"), 10, "steps = 10\nexcavate = [\"part2\"]");
  require_refused(staged + part, "names excavation part 'part2', which the scene does not define");
  // Regions lie in the domain.
  std::string outside = part;
  outside.replace(outside.find("[0.4, 0.5]"), 10, "[1.4, 0.5]");
  require_refused(base + outside, "excavation[0].polygon");
  require_refused(base + "[[excavation]]\nname = \"p\"\npolygon = [[0.0, 0.0], [1.0]]\n",
                  "expected an array of points");
  // Without the effect, parts are refused rather than ignored.
  require_refused(kValid + part, "need the effect 'excavation'");
}

TEST_CASE("an excavation part that takes no particle is an error at build time",
          "[scene][excavation]") {
  // The block fills y in [0, 0.5]; this part lies above it, inside the domain.
  const std::string text = replaced("effects = [\"gravity\", \"failure\"]",
                                    "effects = [\"gravity\", \"failure\", \"excavation\"]") +
                           R"(
[[excavation]]
name = "air"
polygon = [[0.0, 0.7], [0.4, 0.7], [0.4, 0.9], [0.0, 0.9]]
)";
  const Scene s = parse_scene_text(text, "x.toml");
  REQUIRE_THROWS_WITH(build_simulation<2>(s),
                      Catch::Contains("excavation part 'air' takes no particle"));
}

TEST_CASE("a scene with several mistakes reports every one of them", "[scene]") {
  std::string text = replaced("poisson_ratio = 0.3", "poisson_ratio = 0.7");
  text.replace(text.find("density = 1800.0"), 16, "density = -1.0\ncolour = 3");
  text.replace(text.find("steps = 10"), 10, "steps = -2");
  text += "\n[output]\nframe_every = \"often\"\n";
  try {
    (void)parse_scene_text(text, "x.toml");
    FAIL("the scene was accepted");
  } catch (const InputErrors& e) {
    const auto& m = e.messages();
    REQUIRE(m.size() == 5);
    CHECK_THAT(m[0], Catch::StartsWith("x.toml:11: materials[0].density = -1: must be > 0"));
    CHECK_THAT(m[1], Catch::StartsWith("x.toml:14: materials[0].poisson_ratio = 0.7:"));
    CHECK_THAT(m[2], Catch::StartsWith("x.toml:12: materials[0].colour = 3: unknown key"));
    CHECK_THAT(m[3], Catch::StartsWith("x.toml:31: output.frame_every = 'often': expected an "
                                       "integer"));
    CHECK_THAT(m[4], Catch::StartsWith("x.toml:28: stages[0].steps = -2: must be >= 0"));
  }
}

TEST_CASE("a material's keys are its model's", "[scene][materials]") {
  // A strength on a model that never fails is a mistake, named as such.
  require_refused(replaced("model = \"mark\"", "model = \"linear\""),
                  "materials[0].cohesion = 10000: is a key of model 'mark', not of 'linear'");
  require_refused(replaced("model = \"mark\"", "model = \"plastic\""),
                  "materials[0].model = 'plastic': must be one of: " + model_names());
  // The failure mark needs the failure module.
  require_refused(replaced("effects = [\"gravity\", \"failure\"]", "effects = [\"gravity\"]"),
                  "material 'soil' has model 'mark', which needs the effect 'failure'");
  // Mie-Gruneisen takes its own coefficients.
  std::string mie = replaced("model = \"mark\"", "model = \"mie_gruneisen\"");
  mie.replace(mie.find("cohesion = 1e4\nfriction_angle = 30.0"), 36, "c0 = 100.0\ns = 1.5");
  require_refused(mie, "missing required key 'materials[0].gamma'");
  mie.replace(mie.find("s = 1.5"), 7, "s = 1.5\ngamma = 2.0");
  const Scene s = parse_scene_text(mie, "x.toml");
  CHECK(s.materials[0].parameter("c0") == 100.0);
  CHECK(ConstitutiveModel(s.materials[0]).needs_energy());
}

TEST_CASE("the parsed scene is what the file says, the walls apply when it is built",
          "[scene][walls]") {
  const std::string walls = kValid + R"(
[[materials]]
name = "wall"
density = 2500.0
youngs_modulus = 1e9
poisson_ratio = 0.2

[walls]
material = "wall"
soil = "soil"
stiffness_ratio = 5.0
)";
  const Scene s = parse_scene_text(walls, "x.toml");
  CHECK(s.materials[1].youngs_modulus == 1e9);  // as written
  CHECK(built_materials(s)[1].youngs_modulus == 5 * 2e7);
  CHECK(s.resolved.find("youngs_modulus = 1e+09") != std::string::npos);
  // The resolved scene gives the same built materials again.
  const Scene again = parse_scene_text(resolved_scene_toml(s), "resolved.toml");
  CHECK(built_materials(again)[1].youngs_modulus == 5 * 2e7);
  require_refused(kValid + "\n[walls]\nmaterial = \"steel\"\nsoil = \"soil\"\n",
                  "walls.material = 'steel': names no material of the scene");
}

TEST_CASE("the key reference in cases/README.md is the declarations'", "[scene][docs]") {
  std::ifstream in(std::string(IKSPH_SOURCE_DIR) + "/cases/README.md");
  REQUIRE(in);
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> stale, missing;
  (void)with_key_reference(text.str(), stale, missing);
  INFO("run `iksph keys --write cases/README.md`");
  CHECK(missing.empty());
  CHECK(stale.empty());
  // The check is real: a changed default is caught.
  std::string edited = text.str();
  const auto at = edited.find("| `smoothing_ratio` | `1.3` |");
  REQUIRE(at != std::string::npos);
  edited.replace(at, 29, "| `smoothing_ratio` | `1.5` |");
  stale.clear();
  (void)with_key_reference(edited, stale, missing);
  CHECK(stale == std::vector<std::string>{"scene"});
}

TEST_CASE("the modules' numbers reach the parameters by their declarations", "[scene][modules]") {
  const KeySpec& alpha = kViscosityKeys[1];
  const KeySpec& beta = kViscosityKeys[2];
  REQUIRE(alpha.name == "alpha");
  const Scene s = parse_scene_text(kValid, "x.toml", {"physics.viscosity.alpha=2.5"});
  CHECK(s.module_values.get(alpha) == 2.5);
  CHECK(s.module_values.get(beta) == 1.0);  // the declared default
  const PhysicsParameters<2> p = build_parameters<2>(s);
  CHECK(p.modules.get(alpha) == 2.5);
  CHECK(p.modules.get(kViscosityAlpha) == 2.5);
  // A key nobody set reads as its default, from the declaration alone.
  CHECK(ModuleValues().get(kArtificialStressKeys[2]) == 4);
  require_refused(
      replaced("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81]\nviscosity = { alpha = -1.0 }"),
      "physics.viscosity.alpha = -1: must be >= 0");
}
