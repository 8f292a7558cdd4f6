// How a trial of `iksph safety` is judged (apps/iksph/safety_trial.hpp), on made-up histories
// whose verdict is known: soil that slides past the limit fails at once; damped soil whose
// kinetic energy decays stands, but not before two damping times; soil that keeps moving
// fails at the time limit; soil back at the speed it began with stands; a stage end settles
// once at rest and says so when it never is. And the criteria a scene gives: the defaults,
// the [safety] table, and the scenes that cannot be judged.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "apps/iksph/safety_trial.hpp"
#include "engine/core/error.hpp"
#include "engine/scene/scene_parser.hpp"

using namespace iksph;
using iksph::app::TrialCriteria;
using iksph::app::TrialJudge;

namespace {

std::string scene_text(const std::string& effects, const std::string& safety = "",
                       bool damped = true) {
  return R"([scene]
name = "cut"
spacing = 0.5
domain = { lower = [-1.0, -1.0], upper = [11.0, 6.0] }
effects = )" +
         effects + R"(

[[materials]]
name = "clay"
model = "mohr_coulomb"
density = 2000.0
youngs_modulus = 1e8
poisson_ratio = 0.3
cohesion = 1e4

[[materials]]
name = "rock"
density = 2600.0
youngs_modulus = 1e9
poisson_ratio = 0.25

[[bodies]]
name = "clay"
material = "clay"
box = { lower = [0.0, 1.0], upper = [10.0, 5.0] }

[[bodies]]
name = "rock"
material = "rock"
role = "fixed"
box = { lower = [0.0, 0.0], upper = [10.0, 1.0] }

[physics]
damping = 4.0

)" + safety +
         R"(
[[stages]]
name = "stand"
time = 1.0
damping = )" +
         std::string(damped ? "true" : "false") + "\n";
}

// Particles on a lattice of spacing 0.5 m over [0, 10] x [0, 6] where `material_at` gives a
// material (-1: none), as a stage's end state holds them.
ParticleStore<2> lattice(const std::function<int(double, double)>& material_at) {
  ParticleStore<2> store;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 12; ++j) {
      const double x = (i + 0.5) * 0.5, y = (j + 0.5) * 0.5;
      const int m = material_at(x, y);
      if (m < 0) continue;
      const Index p = store.add_particle();
      store.real(Field::position, 0)[p] = x;
      store.real(Field::position, 1)[p] = y;
      store.integer(Field::material)[p] = m;
    }
  return store;
}

TrialCriteria criteria() {
  TrialCriteria c;
  c.displacement_limit = 0.1;
  c.equilibrium = 1e-3;
  c.settle_time = 0.5;
  c.time_limit = 10;
  return c;
}

}  // namespace

TEST_CASE("a trial fails as soon as the control displacement passes the limit",
          "[unit][app][safety]") {
  TrialJudge judge(criteria());
  REQUIRE_FALSE(judge.observe(0.0, 1.0, 0.0, 0.1));
  REQUIRE_FALSE(judge.observe(0.1, 2.0, 0.0999, 0.1));
  const auto verdict = judge.observe(0.2, 2.0, 0.1001, 0.1);  // before the settle time, too
  REQUIRE(verdict);
  CHECK(verdict->failed);
  CHECK(verdict->reason.find("limit") != std::string::npos);
}

TEST_CASE(
    "damped soil stands once its kinetic energy has decayed, not before two damping "
    "times",
    "[unit][app][safety]") {
  TrialJudge judge(criteria());
  const double zeta = 4;  // settle_time = 2 / zeta
  double stood_at = -1;
  for (int k = 0; k <= 1000 && stood_at < 0; ++k) {
    const double t = 0.01 * k;
    // Energy rises for 0.05 s after the strength drops, then decays as exp(-2 zeta t); the
    // particles, at rest at the start, keep moving faster than that: not at rest by speed.
    const double kinetic = t < 0.05 ? 100 * t : 5 * std::exp(-2 * zeta * (t - 0.05));
    if (const auto v = judge.observe(t, kinetic, 0.01, k == 0 ? 1e-4 : 1.0)) {
      REQUIRE_FALSE(v->failed);
      stood_at = t;
    }
  }
  // 1e-3 of the peak is reached ln(1000) / (2 zeta) = 0.86 s after the peak at 0.05 s.
  CHECK(stood_at == Approx(0.05 + std::log(1000.0) / (2 * zeta)).margin(0.011));
  // A faster decay still waits for the settle time.
  TrialJudge quick(criteria());
  CHECK_FALSE(quick.observe(0.0, 1.0, 0.0, 1e-4));
  CHECK_FALSE(quick.observe(0.2, 1e-9, 0.0, 1.0));
  const auto v = quick.observe(0.5, 1e-9, 0.0, 1.0);
  REQUIRE(v);
  CHECK_FALSE(v->failed);
}

TEST_CASE("soil that keeps moving fails at the time limit", "[unit][app][safety]") {
  TrialJudge judge(criteria());
  std::optional<app::TrialVerdict> verdict;
  double t = 0;
  for (; !verdict && t < 20; t += 0.01)  // creeping from rest, below the limit throughout
    verdict = judge.observe(t, 1.0, 0.005 * t, t == 0 ? 1e-5 : 0.005);
  REQUIRE(verdict);
  CHECK(verdict->failed);
  CHECK(t == Approx(10.0).margin(0.02));
  CHECK(verdict->reason.find("time limit") != std::string::npos);
}

TEST_CASE("soil back at the speed it began with stands though its energy ratio stays high",
          "[unit][app][safety]") {
  // The trial's peak kinetic energy is its start's (a numerical floor): the ratio never falls,
  // but the fastest particle moves no faster than at the start.
  TrialJudge judge(criteria());
  REQUIRE_FALSE(judge.observe(0.0, 1e-6, 0.0, 2e-4));
  REQUIRE_FALSE(judge.observe(0.3, 0.9e-6, 1e-5, 3e-4));
  const auto v = judge.observe(0.6, 0.9e-6, 1e-5, 3e-4);
  REQUIRE(v);
  CHECK_FALSE(v->failed);
  // Faster than twice the start, and faster than 1 % of the limit per time limit: not at rest.
  TrialJudge moving(criteria());
  REQUIRE_FALSE(moving.observe(0.0, 1e-6, 0.0, 2e-4));
  CHECK_FALSE(moving.observe(0.6, 0.9e-6, 1e-5, 5e-4));
}

TEST_CASE("a scene's trial criteria: the defaults and the [safety] table", "[unit][app][safety]") {
  const Scene plain = parse_scene_text(scene_text(R"(["gravity", "damping"])"), "cut.toml");
  const TrialCriteria c = app::trial_criteria(plain);
  CHECK(c.materials == std::vector<int>{0});  // the plastic clay, not the rock
  CHECK(c.displacement_limit == 0);           // set from each stage's end (below)
  CHECK(c.soil_height == Approx(4.0));        // the clay's 4 m
  CHECK(c.time_limit == Approx(40 / 4.0));
  CHECK(c.settle_time == Approx(2 / 4.0));
  CHECK(c.equilibrium == Approx(1e-3));
  CHECK(c.control.empty());

  const Scene given = parse_scene_text(scene_text(R"(["gravity", "damping"])",
                                                  "[safety]\ndisplacement_limit = 0.02\n"
                                                  "time_limit = 3.0\ncontrol = [9.5, 4.75]\n"),
                                       "cut.toml");
  const TrialCriteria g = app::trial_criteria(given);
  CHECK(g.displacement_limit == Approx(0.02));
  CHECK(g.scene_limit == Approx(0.02));
  CHECK(g.time_limit == Approx(3.0));
  CHECK(g.control == std::vector<double>{9.5, 4.75});
}

TEST_CASE("scenes whose trials cannot be judged are refused with the reason",
          "[unit][app][safety]") {
  const Scene undamped = parse_scene_text(scene_text(R"(["gravity"])", "", false), "cut.toml");
  CHECK_THROWS_WITH(app::trial_criteria(undamped), Catch::Contains("velocity damping"));
  CHECK_THROWS_WITH(parse_scene_text(scene_text(R"(["gravity", "damping"])",
                                                "[safety]\nmaterials = [\"sand\"]\n"),
                                     "cut.toml"),
                    Catch::Contains("sand"));
  CHECK_THROWS_WITH(
      app::trial_criteria(parse_scene_text(
          scene_text(R"(["gravity", "damping"])", "[safety]\nmaterials = [\"rock\"]\n"),
          "cut.toml")),
      Catch::Contains("no strength to reduce"));
  CHECK_THROWS_WITH(
      app::trial_criteria(parse_scene_text(
          scene_text(R"(["gravity", "damping"])", "[safety]\ntime_limit = 0.4\n"), "cut.toml")),
      Catch::Contains("two damping times"));
}

TEST_CASE("a stage's end settles for trials once at rest, and says when it never is",
          "[unit][app][safety]") {
  const TrialCriteria c = criteria();  // limit 0.1 m, time limit 10 s: rest below 1e-3 m/s
  CHECK_FALSE(app::settled(c, 0.2, 1e-9, 1.0, 0.0));  // before two damping times: not yet
  const auto decayed = app::settled(c, 0.6, 0.5e-3, 1.0, 0.5);
  REQUIRE(decayed);
  CHECK(decayed->starts_with("at rest"));
  // Energy that never fell (its peak is the floor), particles slower than a tenth of the limit
  // per time limit: at rest.
  const auto slow = app::settled(c, 0.6, 1.0, 1.0, 0.9e-3);
  REQUIRE(slow);
  CHECK(slow->starts_with("at rest"));
  CHECK_FALSE(app::settled(c, 0.6, 1.0, 1.0, 1.1e-3));
  const auto moving = app::settled(c, 10.0, 1.0, 1.0, 0.05);
  REQUIRE(moving);
  CHECK(moving->starts_with("still moving"));
}

TEST_CASE("the default displacement limit is 2 % of the free surface's relief",
          "[unit][app][safety]") {
  TrialCriteria c;
  c.materials = {0};  // clay 0 is reduced; 1 is a wall or rock
  c.soil_height = 5;
  // A cut 1.5 m deep in clay 5 m high (over rock up to 1 m): the relief is the cut's height
  // exactly, though the particles' centres lie a quarter metre below the surface.
  const auto cut = [](double x, double y) {
    if (y > 5 || (x > 5 && y > 3.5)) return -1;
    return y < 1 ? 1 : 0;
  };
  const ParticleStore<2> cut_store = lattice(cut);
  CHECK(app::surface_relief(cut_store, c.materials, 0.5) == Approx(1.5).epsilon(1e-12));
  const app::DisplacementLimit limit = app::displacement_limit_for(c, cut_store, 0.5);
  CHECK(limit.metres == Approx(0.03).epsilon(1e-12));
  CHECK(limit.basis == "2 % of the free surface's relief, 1.5 m");

  // A wall reaching 1 m above the ground (the lattice's top row) and 3 m into it, soil only
  // under it: the wall's columns are not the soil's surface, so the relief stays the cut's
  // (2.5 m if they were).
  const ParticleStore<2> walled = lattice([&](double x, double y) {
    if (x > 2 && x < 3) return y < 6.5 ? (y < 2 ? 0 : 1) : -1;
    return cut(x, y);
  });
  CHECK(app::surface_relief(walled, c.materials, 0.5) == Approx(1.5).epsilon(1e-12));

  // Level ground: no relief, so 2 % of the soil's height; a scene's own limit wins.
  const ParticleStore<2> level = lattice([](double, double y) { return y > 5 ? -1 : 0; });
  CHECK(app::surface_relief(level, c.materials, 0.5) == 0);
  const app::DisplacementLimit flat = app::displacement_limit_for(c, level, 0.5);
  CHECK(flat.metres == Approx(0.1));
  CHECK(flat.basis.find("no relief") != std::string::npos);
  c.scene_limit = 0.25;
  CHECK(app::displacement_limit_for(c, cut_store, 0.5).metres == 0.25);

  // Written beside the stage's end and read back by the trials, bit for bit.
  const auto back = app::parse_limit_line(app::limit_line(limit));
  REQUIRE(back);
  CHECK(back->metres == limit.metres);
  CHECK(back->basis == limit.basis);
  CHECK_FALSE(app::parse_limit_line("at rest after 2 s"));
  CHECK_FALSE(app::parse_limit_line("displacement limit inf m: 2 % of the relief"));
  const app::StageNote both = app::parse_stage_note("at rest after 2 s\n" + app::limit_line(limit));
  CHECK(both.start_state == "at rest after 2 s");
  REQUIRE(both.limit);
  CHECK(both.limit->metres == limit.metres);
  // A note of an older version has only the first line: the trials find the limit themselves.
  const app::StageNote old = app::parse_stage_note("still moving after 6 s\n");
  CHECK(old.start_state == "still moving after 6 s");
  CHECK_FALSE(old.limit);
}
