// The arithmetic of a factor of safety by strength reduction (issue 19, `iksph safety`):
//   - the chosen materials' strength divided by a factor F, as `--set` overrides, so that each
//     trial is a normal run whose scene.resolved.toml shows what it ran: c / F,
//     tan(phi) / F and the tensile strength / F; tan(psi) / F too, so that psi stays at most
//     the reduced phi (with psi = 0, as Griffiths & Lane take it, it stays 0);
//   - the search for the factor at which the soil fails: both ends of the range tried first,
//     then the bracket between the largest factor that stood and the smallest that failed cut
//     into equal parts, as many at once as trials run in parallel, until it is narrower than
//     the tolerance (relative to the factor).
// The trials themselves are the command's (safety.cpp); how one is judged is safety_trial.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/scene/scene.hpp"

namespace iksph::app {

// The models whose strength a safety factor reduces: those that let soil flow.
inline bool is_plastic_model(const std::string& model) {
  return model == "mohr_coulomb" || model == "drucker_prager";
}

// `--set` overrides that divide the strength of `materials` (all the plastic ones if empty) by
// `factor`. Throws InputError naming a material that is not there or not plastic, or a scene
// without a plastic material.
inline std::vector<std::string> strength_overrides(const Scene& scene, double factor,
                                                   const std::vector<std::string>& materials) {
  if (!(factor > 0) || !std::isfinite(factor))
    throw InputError("a strength reduction factor must be positive and finite");
  std::vector<const Material*> chosen;
  for (const auto& name : materials) {
    const auto it = std::find_if(scene.materials.begin(), scene.materials.end(),
                                 [&](const Material& m) { return m.name == name; });
    if (it == scene.materials.end())
      throw InputError("material '" + name + "' is not in the scene");
    if (!is_plastic_model(it->model))
      throw InputError("material '" + name + "' has model '" + it->model +
                       "', which has no strength to reduce (mohr_coulomb or drucker_prager)");
    chosen.push_back(&*it);
  }
  if (materials.empty())
    for (const auto& m : scene.materials)
      if (is_plastic_model(m.model)) chosen.push_back(&m);
  if (chosen.empty())
    throw InputError(
        "the scene has no plastic material (mohr_coulomb or drucker_prager): a "
        "safety factor needs soil that can fail and flow");
  const auto degrees = [](double radians) { return radians * 180 / std::numbers::pi; };
  const auto reduced_angle = [&](double deg) {
    return degrees(std::atan(std::tan(deg * std::numbers::pi / 180) / factor));
  };
  std::vector<std::string> out;
  const auto set = [&](const Material& m, const char* key, double value) {
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", value);
    out.push_back("materials." + m.name + "." + key + "=" + text);
  };
  for (const Material* m : chosen) {
    set(*m, "cohesion", m->parameter("cohesion") / factor);
    set(*m, "friction_angle", reduced_angle(m->parameter("friction_angle", 0)));
    const double psi = m->parameter("dilatancy_angle", 0);
    if (psi > 0) set(*m, "dilatancy_angle", reduced_angle(psi));
    const double tensile = m->parameter("tensile_strength");
    if (std::isfinite(tensile)) set(*m, "tensile_strength", tensile / factor);
    // A softening soil's residual strength is reduced with its peak (Softening).
    const double residual_c = m->parameter("residual_cohesion");
    if (std::isfinite(residual_c)) set(*m, "residual_cohesion", residual_c / factor);
    const double residual_phi = m->parameter("residual_friction_angle");
    if (std::isfinite(residual_phi))
      set(*m, "residual_friction_angle", reduced_angle(residual_phi));
  }
  return out;
}

// The search for the factor of safety over trials judged stood or failed.
class FactorSearch {
 public:
  struct Trial {
    double factor;
    bool failed;
  };

  FactorSearch(double low, double high, double tolerance)
      : low_(low), high_(high), tolerance_(tolerance) {
    if (!(low > 0) || !(high > low))
      throw InputError("the range of factors must be 0 < low < high");
    if (!(tolerance >= 1e-4 && tolerance < 1))
      throw InputError("the tolerance must lie between 1e-4 and 1 (a fraction of the factor)");
  }

  void record(double factor, bool failed) { trials_.push_back({factor, failed}); }

  // Why the range cannot give a factor, once its ends are known: nothing when it can.
  std::optional<std::string> problem() const {
    if (const auto t = at(low_); t && t->failed)
      return "the soil fails already at the range's low end, F = " + text(low_) +
             ": lower it (F < 1 means it fails under its own strength)";
    if (const auto t = at(high_); t && !t->failed)
      return "the soil stands at the range's high end, F = " + text(high_) + ": raise it";
    return std::nullopt;
  }

  // The factors to try next, at most `jobs`; none when the search is done or has a problem.
  std::vector<double> next(int jobs) const {
    jobs = std::max(1, jobs);
    std::vector<double> out;
    const bool low_known = at(low_).has_value(), high_known = at(high_).has_value();
    if (!low_known || !high_known) {
      if (!low_known) out.push_back(low_);
      if (!high_known && static_cast<int>(out.size()) < jobs) out.push_back(high_);
      return out;
    }
    if (problem() || done()) return out;
    const double s = stood(), f = failed();
    for (int k = 1; k <= jobs; ++k)
      out.push_back(s + (f - s) * k / (jobs + 1));
    return out;
  }

  bool done() const {
    return at(low_) && at(high_) && !problem() && failed() - stood() <= tolerance_ * stood();
  }

  // The bracket: the largest factor that stood below the smallest that failed.
  double failed() const {
    double f = std::numeric_limits<double>::infinity();
    for (const auto& t : trials_)
      if (t.failed) f = std::min(f, t.factor);
    return f;
  }
  double stood() const {
    double s = 0, f = failed();
    for (const auto& t : trials_)
      if (!t.failed && t.factor < f) s = std::max(s, t.factor);
    return s;
  }
  double estimate() const { return 0.5 * (stood() + failed()); }
  // Trials whose verdict goes against the bracket (stood above a factor that failed): the
  // criterion's noise, which the result should report.
  int inconsistent() const {
    const double f = failed();
    return static_cast<int>(std::count_if(
        trials_.begin(), trials_.end(), [&](const Trial& t) { return !t.failed && t.factor > f; }));
  }
  const std::vector<Trial>& trials() const { return trials_; }

 private:
  // A factor read back from a trial's summary (ten digits) is the one that was asked for.
  std::optional<Trial> at(double factor) const {
    for (const auto& t : trials_)
      if (std::abs(t.factor - factor) <= 1e-9 * factor) return t;
    return std::nullopt;
  }
  static std::string text(double v) {
    char out[32];
    std::snprintf(out, sizeof out, "%.4g", v);
    return out;
  }

  double low_, high_, tolerance_;
  std::vector<Trial> trials_;
};

}  // namespace iksph::app
