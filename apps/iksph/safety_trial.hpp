// How one trial of `iksph safety` is judged (issue 19). A trial is the soil with its strength
// divided by a factor F, run under velocity damping from the end state of a stage, and it ends
// with one of three verdicts:
//   - failed, as soon as the control displacement (since the trial began) passes the limit:
//     soil that moves that far is sliding, whatever it would do later;
//   - stood, after at least two damping times (1 / zeta each), once the kinetic energy has
//     fallen below a fraction of its peak in the trial: standing soil, damped, loses its
//     kinetic energy as exp(-2 zeta t), while a mechanism that slides keeps feeding it; or
//     once the fastest particle of that soil moves no faster than it did when the trial began
//     (twice that, or 1 % of the limit per time limit if more): the trial has added no motion
//     to the stage's end state, though a numerical floor of kinetic energy (the modes of
//     issue 17, where the trial's peak was that floor itself) keeps the ratio from falling;
//   - failed, when the time limit passes without either: no rest is no equilibrium.
// No verdict depends on a step count, so a finer resolution (a smaller dt) judges alike.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/iksph/strength_reduction.hpp"
#include "engine/core/error.hpp"
#include "engine/particles/particle_store.hpp"
#include "engine/physics/damping/damping.hpp"
#include "engine/scene/scene.hpp"

namespace iksph::app {

struct TrialCriteria {
  std::vector<int> materials;     // indices of the materials whose strength is reduced
  std::vector<double> control;    // a point, or empty: the largest displacement
  double scene_limit = 0;         // m: safety.displacement_limit, 0 where the scene gives none
  double displacement_limit = 0;  // m: the limit in effect (displacement_limit_for)
  double soil_height = 0;         // m: the reduced bodies' vertical span
  double equilibrium = 1e-3;      // of the trial's peak kinetic energy
  double settle_time = 0;         // s, before which no trial stands
  double time_limit = 0;          // s
};

// The criteria the scene's [safety] table gives, its defaults filled in. Throws InputError
// for a scene whose trials cannot be judged.
inline TrialCriteria trial_criteria(const Scene& scene) {
  const SceneSafety safety = scene.safety.value_or(SceneSafety{});
  strength_overrides(scene, 1.0, safety.materials);  // throws without a plastic material
  const double zeta =
      scene.effects.has(Effect::damping) ? scene.module_values.get(kDampingRate) : 0;
  if (!(zeta > 0))
    throw InputError(scene.source +
                     ": a safety trial is judged under velocity damping; the scene needs the "
                     "effect 'damping' and physics.damping > 0 (1/s)");
  TrialCriteria c;
  for (std::size_t m = 0; m < scene.materials.size(); ++m) {
    const auto& name = scene.materials[m].name;
    const bool named =
        std::find(safety.materials.begin(), safety.materials.end(), name) != safety.materials.end();
    if (safety.materials.empty() ? is_plastic_model(scene.materials[m].model) : named)
      c.materials.push_back(static_cast<int>(m));
  }
  double bottom = INFINITY, top = -INFINITY;
  for (const auto& b : scene.bodies)
    if (std::find(c.materials.begin(), c.materials.end(), b.material_index) != c.materials.end()) {
      bottom = std::min(bottom, b.box.lower.back());
      top = std::max(top, b.box.upper.back());
    }
  c.control = safety.control;
  c.scene_limit = c.displacement_limit = safety.displacement_limit;
  c.soil_height = std::max(top - bottom, 0.0);
  if (!(c.scene_limit > 0) && !(c.soil_height > 0))
    throw InputError(scene.source +
                     ": [safety] no body of the reduced materials to measure; "
                     "give safety.displacement_limit");
  c.equilibrium = safety.equilibrium;
  c.settle_time = 2 / zeta;
  c.time_limit = safety.time_limit > 0 ? safety.time_limit : 40 / zeta;
  if (c.time_limit <= c.settle_time)
    throw InputError(scene.source + ": safety.time_limit must exceed two damping times (" +
                     std::to_string(c.settle_time) + " s)");
  return c;
}

// The height between the highest and the lowest point of the reduced soil's free surface: in
// columns two particle spacings wide (along every axis but the vertical, the last), the
// top-most particle of each column whose top-most particle is of a reduced material (a
// column topped by a wall is not the soil's surface). Particle centres lie half a spacing
// below the surface everywhere, so their differences are the surface's.
template <int D>
double surface_relief(const ParticleStore<D>& store, const std::vector<int>& materials,
                      double spacing) {
  std::map<std::array<long, D - 1>, std::pair<double, bool>> tops;  // top, of reduced soil
  const auto material = store.integer(Field::material);
  const auto height = store.real(Field::position, D - 1);
  for (Index i = 0; i < store.size(); ++i) {
    std::array<long, D - 1> column;
    for (int d = 0; d < D - 1; ++d)
      column[d] = std::lround(std::floor(store.real(Field::position, d)[i] / (2 * spacing)));
    const bool reduced =
        std::find(materials.begin(), materials.end(), material[i]) != materials.end();
    auto [top, inserted] = tops.try_emplace(column, height[i], reduced);
    if (!inserted && height[i] > top->second.first) top->second = {height[i], reduced};
  }
  double highest = -INFINITY, lowest = INFINITY;
  for (const auto& [column, top] : tops)
    if (top.second) highest = std::max(highest, top.first), lowest = std::min(lowest, top.first);
  return highest >= lowest ? highest - lowest : 0.0;
}

// The fraction of the surface's relief (the slope's or the cut's height) that a trial's soil
// may move before it counts as sliding, when the scene gives no safety.displacement_limit:
// 2 % keeps a trial in small deformation, where a mechanism that has begun to slide cannot
// arrest by changing the ground's shape (cases/README.md, "Factor of safety").
inline constexpr double kReliefFraction = 0.02;

// A trial's displacement limit and how it was found.
struct DisplacementLimit {
  double metres = 0;
  std::string basis;
};

// The displacement limit for trials from a stage's end state `store`: the scene's, or 2 % of
// the free surface's relief; on ground with no relief (under two spacings) 2 % of the reduced
// soil's height.
template <int D>
DisplacementLimit displacement_limit_for(const TrialCriteria& c, const ParticleStore<D>& store,
                                         double spacing) {
  char text[160];
  if (c.scene_limit > 0) return {c.scene_limit, "safety.displacement_limit"};
  const double relief = surface_relief(store, c.materials, spacing);
  if (relief >= 2 * spacing) {
    std::snprintf(text, sizeof text, "2 %% of the free surface's relief, %.4g m", relief);
    return {kReliefFraction * relief, text};
  }
  std::snprintf(text, sizeof text,
                "2 %% of the soil's height, %.4g m (the free surface has no relief)",
                c.soil_height);
  return {kReliefFraction * c.soil_height, text};
}

// The limit as the base run writes it beside a settled stage end, for the trials and the
// search to read back exactly.
inline std::string limit_line(const DisplacementLimit& limit) {
  char text[64];
  std::snprintf(text, sizeof text, "displacement limit %.17g m: ", limit.metres);
  return text + limit.basis;
}

inline std::optional<DisplacementLimit> parse_limit_line(const std::string& line) {
  DisplacementLimit limit;
  int end = 0;
  if (std::sscanf(line.c_str(), "displacement limit %lf m: %n", &limit.metres, &end) != 1 ||
      end == 0 || !(limit.metres > 0) || !std::isfinite(limit.metres))
    return std::nullopt;
  limit.basis = line.substr(static_cast<std::size_t>(end));
  return limit;
}

// What the base run wrote beside a settled stage end: how the settling ended (its first
// line) and the trials' displacement limit (its second; absent from older folders).
struct StageNote {
  std::string start_state;
  std::optional<DisplacementLimit> limit;
};
inline StageNote parse_stage_note(const std::string& text) {
  StageNote note;
  std::istringstream lines(text);
  std::string limit;
  std::getline(lines, note.start_state);
  if (std::getline(lines, limit)) note.limit = parse_limit_line(limit);
  return note;
}

// The base run's settling of a stage's end state before trials start from it (the source's
// pit ends its stages mid-response): damped, at full strength, until the kinetic energy has
// fallen below the equilibrium fraction of its peak, or the fastest particle would not move
// a tenth of the displacement limit in a time limit (slower than that, a trial could not
// tell the motion from its own), or the time limit passes. Returns how it ended once it has;
// the trials' "back to its start speed" rest then means back to rest.
inline std::optional<std::string> settled(const TrialCriteria& c, double time, double kinetic,
                                          double peak, double fastest) {
  char text[160];
  if (time >= c.settle_time &&
      (kinetic <= c.equilibrium * peak || fastest <= 0.1 * c.displacement_limit / c.time_limit)) {
    std::snprintf(text, sizeof text,
                  "at rest after %.4g s (kinetic energy %.3g of its peak, "
                  "the fastest particle at %.3g m/s)",
                  time, peak > 0 ? kinetic / peak : 0.0, fastest);
    return text;
  }
  if (time >= c.time_limit) {
    std::snprintf(text, sizeof text,
                  "still moving after %.4g s (kinetic energy %.3g of its "
                  "peak, the fastest particle at %.3g m/s)",
                  time, peak > 0 ? kinetic / peak : 0.0, fastest);
    return text;
  }
  return std::nullopt;
}

struct TrialVerdict {
  bool failed = false;
  std::string reason;
};

// Fed what the trial measures as it goes; gives the verdict once there is one.
class TrialJudge {
 public:
  explicit TrialJudge(TrialCriteria criteria) : c_(std::move(criteria)) {}

  // `time` since the trial began (s), the kinetic energy (J), the control displacement (m) and
  // the speed of the reduced soil's fastest particle (m/s).
  std::optional<TrialVerdict> observe(double time, double kinetic, double displacement,
                                      double fastest) {
    if (!started_) start_speed_ = fastest, started_ = true;
    peak_ = std::max(peak_, kinetic);
    largest_ = std::max(largest_, displacement);
    char text[200];
    if (displacement > c_.displacement_limit) {
      std::snprintf(text, sizeof text,
                    "the control displacement reached %.4g m (limit %.4g m) after %.4g s",
                    displacement, c_.displacement_limit, time);
      return TrialVerdict{true, text};
    }
    if (time >= c_.settle_time && kinetic <= c_.equilibrium * peak_) {
      std::snprintf(text, sizeof text,
                    "at rest after %.4g s: kinetic energy %.3g J, below %.3g of its peak %.3g J; "
                    "control displacement %.4g m",
                    time, kinetic, c_.equilibrium, peak_, displacement);
      return TrialVerdict{false, text};
    }
    if (time >= c_.settle_time && fastest <= rest_speed()) {
      std::snprintf(text, sizeof text,
                    "at rest after %.4g s: the fastest particle at %.3g m/s, below %.3g m/s; "
                    "control displacement %.4g m",
                    time, fastest, rest_speed(), displacement);
      return TrialVerdict{false, text};
    }
    if (time >= c_.time_limit) {
      std::snprintf(text, sizeof text,
                    "no rest within the time limit %.4g s: kinetic energy %.3g of its peak, the "
                    "fastest particle at %.3g m/s; control displacement %.4g m",
                    c_.time_limit, peak_ > 0 ? kinetic / peak_ : 0.0, fastest, displacement);
      return TrialVerdict{true, text};
    }
    return std::nullopt;
  }

  // The speed of soil at rest: no more than at the start, or so slow that it would not move
  // 1 % of the limit in the whole trial.
  double rest_speed() const {
    return std::max(2 * start_speed_, 0.01 * c_.displacement_limit / c_.time_limit);
  }
  double peak_kinetic() const { return peak_; }
  double largest_displacement() const { return largest_; }
  const TrialCriteria& criteria() const { return c_; }

 private:
  TrialCriteria c_;
  double peak_ = 0, largest_ = 0, start_speed_ = 0;
  bool started_ = false;
};

}  // namespace iksph::app
