// `iksph check`'s warnings of fragile set-ups (engine/scene/scene_warnings.hpp): each fragile
// thing is named, and the project's own cases raise none.
#include <catch2/catch.hpp>

#include <filesystem>

#include "engine/scene/scene_parser.hpp"
#include "engine/scene/scene_warnings.hpp"

using namespace iksph;

namespace {

// A block on a fixed base `base_layers` thick, a surround of `layers` on a second body.
std::string scene_text(double ratio, int base_layers, int stress_layers) {
  char text[2048];
  std::snprintf(text, sizeof text, R"([scene]
name = "w"
spacing = 0.1
smoothing_ratio = %g
domain = { lower = [-1.0, -1.0], upper = [3.0, 2.0] }
effects = ["stress_boundary"]

[[materials]]
name = "soil"
density = 1800.0
youngs_modulus = 2e7
poisson_ratio = 0.3

[[bodies]]
name = "block"
material = "soil"
box = { lower = [0.0, 0.0], upper = [1.0, 1.0] }

[[bodies]]
name = "base"
material = "soil"
role = "fixed"
box = { lower = [0.0, %g], upper = [1.0, 0.0] }

[[bodies]]
name = "framed"
material = "soil"
box = { lower = [1.8, 0.2], upper = [2.2, 0.6] }
surround = { stress_layers = %d, fixed_layers = 1, pressure = 1e5 }

[[stages]]
name = "s"
steps = 1
)",
                ratio, -0.1 * base_layers, stress_layers);
  return text;
}

bool any_mentions(const std::vector<std::string>& warnings, const std::string& fragment) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.find(fragment) != std::string::npos; });
}

}  // namespace

TEST_CASE("check warns of h/dx outside the studied range and of boundaries thinner than 2h",
          "[unit][scene]") {
  // 3 base layers and 5 + 1 surround layers at h/dx 1.3: the support is 2.6 dx, all covered.
  CHECK(fragile_setup_warnings(parse_scene_text(scene_text(1.3, 3, 5), "w.toml")).empty());
  const auto warnings = fragile_setup_warnings(parse_scene_text(scene_text(1.5, 2, 1), "w.toml"));
  CHECK(warnings.size() == 3);
  CHECK(any_mentions(warnings, "scene.smoothing_ratio = 1.5"));
  CHECK(any_mentions(warnings, "body 'base': 0.2 m (2 dx) thick"));
  CHECK(any_mentions(warnings, "body 'framed': its surround is 2 layers"));
}

TEST_CASE("the project's cases raise no fragile-set-up warning", "[unit][scene]") {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(IKSPH_SOURCE_DIR "/cases")) {
    if (entry.path().extension() != ".toml") continue;
    ++scenes;
    const auto warnings = fragile_setup_warnings(parse_scene_file(entry.path().string()));
    INFO(entry.path().filename().string() << ": " << (warnings.empty() ? "" : warnings[0]));
    CHECK(warnings.empty());
  }
  CHECK(scenes >= 10);
}

TEST_CASE("check warns of held fixed layers thinner than 2h", "[unit][scene]") {
  auto with = [](const std::string& surround) {
    std::string text = scene_text(1.3, 3, 5);
    const std::string old = "surround = { stress_layers = 5, fixed_layers = 1, pressure = 1e5 }";
    text.replace(text.find(old), old.size(), "surround = { " + surround + ", pressure = 1e5 }");
    return fragile_setup_warnings(parse_scene_text(text, "w.toml"));
  };
  const auto thin = with("stress_layers = 5, fixed_layers = 1, hold_fixed = true");
  CHECK(thin.size() == 1);
  CHECK(any_mentions(thin, "its surround holds 1 fixed layer(s) (0.1 m)"));
  CHECK(any_mentions(thin, "use 3 fixed layers"));
  CHECK(with("stress_layers = 5, fixed_layers = 3, hold_fixed = true").empty());
}

TEST_CASE("check warns of the corrected formulation with thin or free fixed surround layers",
          "[unit][scene]") {
  auto with = [](const std::string& surround) {
    std::string text = scene_text(1.3, 3, 5);
    const std::string old = "surround = { stress_layers = 5, fixed_layers = 1, pressure = 1e5 }";
    text.replace(text.find(old), old.size(), "surround = { " + surround + ", pressure = 1e5 }");
    text += "\n[physics]\nformulation = \"corrected\"\n";
    return fragile_setup_warnings(parse_scene_text(text, "w.toml"));
  };
  const auto free = with("stress_layers = 5, fixed_layers = 3");
  CHECK(free.size() == 1);
  CHECK(any_mentions(free, "physics.formulation = \"corrected\" with a surround of 3 free"));
  CHECK(any_mentions(free, "hold_fixed = true, fixed_layers = 3"));
  CHECK(with("stress_layers = 5, fixed_layers = 1").size() == 1);
  CHECK(with("stress_layers = 5, fixed_layers = 3, hold_fixed = true").empty());
}

TEST_CASE("check warns of a box that is not a whole number of dx under the per-body lattice",
          "[unit][scene]") {
  std::string text = scene_text(1.3, 3, 5);
  const std::string old = "upper = [1.0, 1.0]";
  text.replace(text.find(old), old.size(), "upper = [1.05, 1.0]");
  const auto warnings = fragile_setup_warnings(parse_scene_text(text, "w.toml"));
  CHECK(warnings.size() == 1);
  CHECK(any_mentions(warnings, "body 'block': 10.5 dx along x, not a whole number"));
  // One lattice for every body: no seam, no warning.
  text.replace(text.find("[scene]\n"), 8, "[scene]\nlattice = \"shared\"\n");
  CHECK(fragile_setup_warnings(parse_scene_text(text, "w.toml")).empty());
}
