#include "apps/iksph/runner.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "apps/iksph/progress.hpp"
#include "apps/iksph/results.hpp"
#include "apps/iksph/safety_trial.hpp"
#include "apps/iksph/thread_governor.hpp"
#include "engine/core/error.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/bytes.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/particle_output.hpp"
#include "engine/io/profiles.hpp"
#include "engine/io/vtu_writer.hpp"
#include "engine/scene/scene_build.hpp"
#include "engine/scene/scene_parser.hpp"
#include "engine/scene/scene_warnings.hpp"

namespace iksph::app {

namespace fs = std::filesystem;

namespace {

// Where the schedule stands: the stage, and what an equilibrium or timed stage measures from.
struct StageCursor {
  std::size_t stage = 0;
  bool started = false;  // its excavation done, its start recorded
  long first_step = 0;
  double start_time = 0;
  double peak_kinetic = 0;
};

std::string program_state(const StageCursor& c, const ResultsState& r) {
  ByteWriter out;
  out.put<std::uint64_t>(c.stage);
  out.put<std::uint8_t>(c.started);
  out.put<std::int64_t>(c.first_step);
  out.put(c.start_time);
  out.put(c.peak_kinetic);
  out.put_string(r.history);
  out.put_string(r.profiles);
  out.put<std::uint64_t>(r.reference.size());
  out.put_array(std::span<const double>(r.reference));
  out.put<std::uint64_t>(r.frames.size());
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    out.put(r.frames[k].time);
    out.put_string(r.frames[k].file);
    out.put_string(r.labels[k]);
  }
  return out.bytes();
}

void read_program_state(const std::string& bytes, const std::string& what, StageCursor& c,
                        ResultsState& r) {
  ByteReader in(bytes, what);
  c.stage = in.get<std::uint64_t>();
  c.started = in.get<std::uint8_t>() != 0;
  c.first_step = in.get<std::int64_t>();
  c.start_time = in.get<double>();
  c.peak_kinetic = in.get<double>();
  r.history = in.get_string();
  r.profiles = in.get_string();
  r.reference.resize(in.get<std::uint64_t>());
  in.get_array(std::span<double>(r.reference));
  const auto frames = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < frames; ++k) {
    const double time = in.get<double>();
    r.frames.push_back({time, in.get_string()});
    r.labels.push_back(in.get_string());
  }
}

// Steps a stage will still take, where that can be known.
double remaining_steps(const Scene& scene, std::size_t stage, long in_stage, double stage_time,
                       double dt) {
  double total = 0;
  for (std::size_t k = stage; k < scene.stages.size(); ++k) {
    const auto& s = scene.stages[k];
    const long done = k == stage ? in_stage : 0;
    if (s.equilibrium > 0) return -1;
    if (s.duration > 0)
      total += dt > 0 ? (s.duration - (k == stage ? stage_time : 0)) / dt : 0;
    else
      total += static_cast<double>(s.steps - done);
  }
  return total;
}

// Steps between in-memory copies of the state, the frame a numerical fault falls back to.
constexpr long kLastGoodEvery = 100;

fs::path checkpoint_path(const fs::path& dir, long step) {
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint_%012ld.ckpt", step);
  return dir / "checkpoints" / name;
}

// Newest first (the names carry zero-padded steps).
std::vector<fs::path> checkpoints_in(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir / "checkpoints", error))
    if (entry.path().extension() == ".ckpt") found.push_back(entry.path());
  std::sort(found.rbegin(), found.rend());
  return found;
}

// The newest checkpoint in dir that reads back whole; a damaged newer one is reported and
// passed over. A checkpoint of another scene is refused outright.
template <int D>
Checkpoint<D> newest_valid_checkpoint(const fs::path& dir, std::uint64_t fingerprint,
                                      const Scene& scene) {
  const auto files = checkpoints_in(dir);
  if (files.empty())
    throw InputError(dir.string() +
                     ": no checkpoint to resume from (runs write them with --checkpoint-every N)");
  std::string problem;
  for (const auto& file : files) {
    try {
      Checkpoint<D> c = read_checkpoint<D>(file);
      if (c.scene_fingerprint != fingerprint)
        throw InputError(file.string() + ": written for another scene than " + scene.source +
                         " (or with other --set values); resume with the scene and options "
                         "that wrote it");
      return c;
    } catch (const InputError& e) {
      if (std::string(e.what()).find("another scene") != std::string::npos) throw;
      problem = e.what();
      if (file != files.back())
        std::fprintf(stderr, "iksph: %s; trying an older checkpoint\n", e.what());
    }
  }
  throw InputError(problem + "; no valid checkpoint is left in " + dir.string());
}

template <int D>
void save_checkpoint(Simulation<D>& sim, std::uint64_t fingerprint, const StageCursor& cursor,
                     Results<D>& results) {
  auto scope = sim.timer().measure(Phase::output);
  fs::create_directories(results.dir() / "checkpoints");
  results.write_history();
  write_checkpoint(
      checkpoint_path(results.dir(), sim.steps()),
      Checkpoint<D>{sim.snapshot(), fingerprint, program_state(cursor, results.state())});
  // The newest two stay: the older is the fallback should the newest be damaged.
  const auto files = checkpoints_in(results.dir());
  for (std::size_t k = 2; k < files.size(); ++k)
    fs::remove(files[k]);
}

// The end state of stage `stage` (0-based), settled, written with --settled-end.
template <int D>
void save_stage_checkpoint(Simulation<D>& sim, std::uint64_t fingerprint, std::size_t stage,
                           const fs::path& dir) {
  auto scope = sim.timer().measure(Phase::output);
  fs::create_directories(dir / "stage_ends");
  write_checkpoint(stage_checkpoint_path(dir, stage),
                   Checkpoint<D>{sim.snapshot(), fingerprint, std::string()});
}

Index part_index(const Scene& scene, const std::string& name) {
  const auto it = std::find_if(scene.excavation.begin(), scene.excavation.end(),
                               [&](const SceneExcavation& e) { return e.name == name; });
  return static_cast<Index>(it - scene.excavation.begin());
}

// Removes what the stage's gradual releases owe by now; returns whether all are done.
template <int D>
bool release_due(const Scene& scene, Simulation<D>& sim, const StageCursor& cursor,
                 Progress& progress, bool quiet) {
  const SceneStage& stage = scene.stages[cursor.stage];
  const double elapsed = sim.time() - cursor.start_time;
  bool done = true;
  for (const auto& name : stage.excavate) {
    const Index part = part_index(scene, name);
    const SceneExcavation& e = scene.excavation[part];
    if (e.release == Release::sudden) continue;
    const ReleaseSchedule schedule = release_schedule(e, D);
    const Index removed = sim.excavate(part, schedule.level(elapsed));
    done = done && schedule.done(elapsed);
    if (!quiet && removed > 0 && e.release == Release::slices) {
      progress.finish();
      std::printf("stage %s: part %s, a slice down to %.4g m (%d particles)\n", stage.name.c_str(),
                  name.c_str(), std::max(schedule.level(elapsed), schedule.bottom), removed);
    }
  }
  return done;
}

template <int D>
void begin_stage(const Scene& scene, Simulation<D>& sim, StageCursor& cursor, Progress& progress,
                 bool quiet) {
  const SceneStage& stage = scene.stages[cursor.stage];
  for (const auto& name : stage.excavate) {
    const SceneExcavation& e = scene.excavation[part_index(scene, name)];
    if (e.release != Release::sudden) {
      if (!quiet)
        std::printf("stage %s: releasing part %s over %.4g s (%s)\n", stage.name.c_str(),
                    name.c_str(), e.release_time, e.release == Release::ramp ? "ramp" : "slices");
      continue;
    }
    const Index removed = sim.excavate(part_index(scene, name));
    if (!quiet) {
      progress.finish();
      std::printf("stage %s: excavated part %s (%d particles)\n", stage.name.c_str(), name.c_str(),
                  removed);
    }
  }
  cursor.started = true;
  cursor.first_step = sim.steps();
  cursor.start_time = sim.time();
  cursor.peak_kinetic = 0;
  release_due(scene, sim, cursor, progress, quiet);
}

template <int D>
bool stage_ended(const SceneStage& stage, const Simulation<D>& sim, StageCursor& cursor) {
  const long in_stage = sim.steps() - cursor.first_step;
  if (stage.equilibrium > 0) {
    // The kinetic energy is an O(N) sum: only an equilibrium stage pays for it each step.
    const double kinetic = sim.energies().kinetic;
    cursor.peak_kinetic = std::max(cursor.peak_kinetic, kinetic);
    return (in_stage >= 10 && kinetic <= stage.equilibrium * cursor.peak_kinetic) ||
           in_stage >= stage.max_steps;
  }
  return stage.duration > 0 ? sim.time() - cursor.start_time >= stage.duration
                            : in_stage >= stage.steps;
}

// The whole state of a run in progress, and how it is driven through the schedule.
template <int D>
class Run {
 public:
  // `start`: a state to begin from instead of the scene's (a safety trial's stage end).
  Run(const Scene& scene, const RunOptions& options,
      std::optional<typename Simulation<D>::Snapshot> start = std::nullopt)
      : scene_(scene),
        options_(options),
        fingerprint_(fnv1a(resolved_scene_toml(scene))),
        sim_(build_simulation<D>(scene)),
        progress_(options.quiet) {
    const fs::path dir = !options.resume.empty() ? fs::path(options.resume)
                         : options.out.empty()   ? fs::path("results") / scene.name
                                                 : fs::path(options.out);
    ResultsState so_far;
    if (!options.resume.empty()) {
      Checkpoint<D> c = newest_valid_checkpoint<D>(dir, fingerprint_, scene);
      read_program_state(c.program_state, "the checkpoint's program state", cursor_, so_far);
      sim_.restore(std::move(c.state));
      resumed_from_ = sim_.steps();
    }
    if (start) sim_.restore(std::move(*start));
    if (resumed_from_ < 0 && !start && scene.geostatic && scene.geostatic->balance)
      balance_start(*scene.geostatic);
    if (!options.trace.empty()) sim_.timer().record_trace(true);
    if (options.threads == 0) governor_.emplace(omp_get_max_threads());
    results_.emplace(scene, dir, std::move(so_far));
    if (resumed_from_ < 0)
      results_->frame(sim_, start ? "trial start" : "start");
    else if (!options.quiet)
      std::printf("resuming %s at step %ld (stage %zu of %zu)\n", dir.c_str(), sim_.steps(),
                  cursor_.stage + 1, scene.stages.size());
    last_good_ = sim_.snapshot();
    // The rate counts the stages' steps from here: not the balance's time, nor a resume's
    // steps done before.
    progress_.restart(sim_.steps());
  }

  static std::string format_position(const Vec<D>& x) {
    std::string out = "(";
    for (int d = 0; d < D; ++d) {
      char part[32];
      std::snprintf(part, sizeof part, "%s%.4g", d ? ", " : "", x[d]);
      out += part;
    }
    return out + ") m";
  }

  // [geostatic] balance: before anything is written, so that a start that does not balance
  // leaves no results.
  void balance_start(const SceneGeostatic& geostatic) {
    const Real zeta = sim_.parameters().modules.get(kDampingRate);
    const Real limit = 40 / zeta;
    if (!options_.quiet) {
      std::printf("balancing the in-situ state in place (at most %.3g s of relaxation)...\n",
                  limit);
      std::fflush(stdout);
    }
    const auto b = sim_.balance_in_place(geostatic.balance_tolerance, limit);
    const Real g = sim_.parameters().gravity.norm();
    if (!b.converged) {
      char message[512];
      std::snprintf(message, sizeof message,
                    "%s: geostatic.balance: not at rest after %.3g s (40 / physics.damping) of "
                    "relaxation: largest acceleration %.3g g, speed %.3g m/s (particle %d at "
                    "%s; tolerance %.3g g); raise balance_tolerance or look for a body that "
                    "cannot carry its weight",
                    scene_.source.c_str(), b.time, b.largest_acceleration / g, b.largest_speed,
                    b.fastest, format_position(b.fastest_at).c_str(), geostatic.balance_tolerance);
      throw InputError(message);
    }
    if (!options_.quiet)
      std::printf(
          "balanced start: %ld steps (%.3g s) of relaxation in place, largest "
          "acceleration left %.2g g\n",
          b.steps, b.time, b.largest_acceleration / g);
  }

  // Returns the status line of the summary.
  std::string drive() {
    try {
      for (; cursor_.stage < scene_.stages.size(); ++cursor_.stage, cursor_.started = false) {
        const SceneStage& stage = scene_.stages[cursor_.stage];
        sim_.parameters().damped = stage.damping;
        releasing_ = gradual(stage);
        if (!cursor_.started) begin_stage(scene_, sim_, cursor_, progress_, options_.quiet);
        const bool stopped = !run_stage(stage);
        results_->frame(sim_, stage.name);
        if (stopped) return "stopped after --max-steps " + std::to_string(options_.max_steps);
        results_->stage_end(sim_, stage.name,
                            static_cast<int>(cursor_.stage) == reference_stage(scene_));
        if (std::find(options_.settled_ends.begin(), options_.settled_ends.end(), stage.name) !=
            options_.settled_ends.end())
          save_settled_end(cursor_.stage);
        if (stage.name == options_.stop_after) return "stopped after stage " + stage.name;
      }
      return "done";
    } catch (const NumericalFault& fault) {
      progress_.finish();
      std::fprintf(stderr, "iksph: numerical fault: %s\n", fault.what());
      // The state at the fault is not worth showing; the last one that passed every check is.
      sim_.restore(std::move(last_good_));
      results_->frame(sim_, "last good");
      std::fprintf(stderr, "iksph: the last good state (step %ld) is the last frame in %s\n",
                   sim_.steps(), results_->dir().c_str());
      return std::string("numerical fault: ") + fault.what();
    }
  }

  // A safety trial: damped, from the state the run began with, until the judge's verdict
  // (safety_trial.hpp). A numerical fault ends it as failed: soil at rest does not fault.
  TrialVerdict drive_trial(TrialJudge& judge) {
    const std::string stage = "trial";
    sim_.parameters().damped = true;
    const double start = sim_.time();
    const std::vector<double> from = positions_by_id(sim_.particles());
    const auto control = control_particle(judge.criteria());
    try {
      for (long n = 0;; ++n) {
        if (options_.max_steps > 0 && sim_.steps() >= options_.max_steps)
          return {true, "stopped by --max-steps " + std::to_string(options_.max_steps) +
                            " before a verdict"};
        if (n % kJudgeEvery == 0) {
          const auto [moved, fastest] = trial_motion(judge.criteria(), from, control);
          if (auto verdict =
                  judge.observe(sim_.time() - start, sim_.energies().kinetic, moved, fastest))
            return *verdict;
        }
        step();
        if (sim_.steps() % scene_.output.history_every == 0) results_->history_row(sim_, stage);
        if (progress_.due())
          progress_.update({stage, 1, 1, sim_.steps(), sim_.time(), failed_count(sim_),
                            (judge.criteria().time_limit - (sim_.time() - start)) /
                                std::max(sim_.last_time_step(), Real(1e-30))});
      }
    } catch (const NumericalFault& fault) {
      progress_.finish();
      sim_.restore(std::move(last_good_));
      return {true, std::string("a numerical fault: ") + fault.what()};
    }
  }

  Simulation<D>& sim() { return sim_; }
  const std::optional<ThreadGovernor>& governor() const { return governor_; }
  Results<D>& results() { return *results_; }
  Progress& progress() { return progress_; }
  long resumed_from() const { return resumed_from_; }

 private:
  // Steps the stage to its end; false when --max-steps stopped it first.
  bool run_stage(const SceneStage& stage) {
    const auto& out = scene_.output;
    // A stage lasts at least as long as its gradual releases.
    bool released = !releasing_;
    while (!stage_ended(stage, sim_, cursor_) || !released) {
      if (options_.max_steps > 0 && sim_.steps() >= options_.max_steps) return false;
      if (!released) released = release_due(scene_, sim_, cursor_, progress_, options_.quiet);
      step();
      const long step = sim_.steps();
      if (step % out.history_every == 0) results_->history_row(sim_, stage.name);
      if (out.frame_every > 0 && step % out.frame_every == 0) results_->frame(sim_);
      if (step % kLastGoodEvery == 0) last_good_ = sim_.snapshot();
      if (options_.checkpoint_every > 0 && step % options_.checkpoint_every == 0)
        save_checkpoint(sim_, fingerprint_, cursor_, *results_);
      if (progress_.due()) report_progress(stage);
    }
    return true;
  }

  // The stage's end state settled at rest, written for trials; the schedule then goes on from
  // the state as the stage left it, so that later stages do not change.
  void save_settled_end(std::size_t stage) {
    auto as_left = sim_.snapshot();
    TrialCriteria c = trial_criteria(scene_);
    const DisplacementLimit limit = displacement_limit_for(c, sim_.particles(), scene_.spacing);
    c.displacement_limit = limit.metres;
    sim_.parameters().damped = true;
    const double start = sim_.time();
    const std::vector<double> from = positions_by_id(sim_.particles());
    double peak = 0;
    std::optional<std::string> how;
    try {
      for (long n = 0; !how; ++n) {
        if (n % kJudgeEvery == 0) {
          const double kinetic = sim_.energies().kinetic;
          peak = std::max(peak, kinetic);
          how = settled(c, sim_.time() - start, kinetic, peak, trial_motion(c, from, -1).second);
          if (how) break;
        }
        step();
      }
    } catch (const NumericalFault& fault) {
      // Soil that faults while it settles at full strength is not at rest: its trials start
      // from the stage's end as it was, and the search says so.
      how = std::string("still moving: a numerical fault while settling (") + fault.what() + ")";
      sim_.restore(as_left);
    }
    save_stage_checkpoint(sim_, fingerprint_, stage, results_->dir());
    AtomicFile note(stage_note_path(results_->dir(), stage));
    note.stream() << *how << '\n' << limit_line(limit) << '\n';
    note.commit();
    if (!options_.quiet)
      std::printf("stage %s: settled for trials, %s; trials fail past %.4g m (%s)\n",
                  scene_.stages[stage].name.c_str(), how->c_str(), limit.metres,
                  limit.basis.c_str());
    sim_.restore(std::move(as_left));
    sim_.parameters().damped = scene_.stages[stage].damping;
  }

  // One step, on the count measured fastest under --threads auto.
  void step() {
    if (governor_)
      governor_->step(sim_);
    else
      sim_.step();
  }

  // Steps between a trial's verdicts: the kinetic energy and the displacement are O(N) sums.
  static constexpr long kJudgeEvery = 10;

  // The id of the reduced soil's particle nearest the control point, or -1 for none given.
  Index control_particle(const TrialCriteria& c) const {
    if (c.control.empty()) return -1;
    const auto& store = sim_.particles();
    Index best = -1;
    double nearest = INFINITY;
    for (Index i = 0; i < store.size(); ++i) {
      if (!counted(c, i)) continue;
      double r2 = 0;
      for (int d = 0; d < D; ++d)
        r2 += std::pow(store.real(Field::position, d)[i] - c.control[d], 2);
      if (r2 < nearest) nearest = r2, best = store.integer(Field::id)[i];
    }
    return best;
  }

  bool counted(const TrialCriteria& c, Index i) const {
    const int m = sim_.particles().integer(Field::material)[i];
    return std::find(c.materials.begin(), c.materials.end(), m) != c.materials.end();
  }

  // The control displacement since the trial began (the control particle's, or the largest
  // of the reduced soil's) and the speed of that soil's fastest particle.
  std::pair<double, double> trial_motion(const TrialCriteria& c, const std::vector<double>& from,
                                         Index control) const {
    const auto& store = sim_.particles();
    double moved = 0, fastest2 = 0;
    for (Index i = 0; i < store.size(); ++i) {
      if (!counted(c, i)) continue;
      const Index id = store.integer(Field::id)[i];
      double r2 = 0, v2 = 0;
      for (int d = 0; d < D; ++d) {
        r2 += std::pow(
            store.real(Field::position, d)[i] - from[static_cast<std::size_t>(id) * D + d], 2);
        v2 += std::pow(store.real(Field::velocity, d)[i], 2);
      }
      fastest2 = std::max(fastest2, v2);
      if (control < 0 || id == control) moved = std::max(moved, std::sqrt(r2));
    }
    return {moved, std::sqrt(fastest2)};
  }

  // Whether the stage removes a part gradually (only then does each step ask).
  bool gradual(const SceneStage& stage) const {
    return std::any_of(stage.excavate.begin(), stage.excavate.end(), [&](const std::string& n) {
      return scene_.excavation[part_index(scene_, n)].release != Release::sudden;
    });
  }

  void report_progress(const SceneStage& stage) {
    const long in_stage = sim_.steps() - cursor_.first_step;
    progress_.update({stage.name, static_cast<int>(cursor_.stage + 1),
                      static_cast<int>(scene_.stages.size()), sim_.steps(), sim_.time(),
                      failed_count(sim_),
                      remaining_steps(scene_, cursor_.stage, in_stage,
                                      sim_.time() - cursor_.start_time, sim_.last_time_step())});
  }

  const Scene& scene_;
  const RunOptions& options_;
  std::uint64_t fingerprint_;
  Simulation<D> sim_;
  Progress progress_;
  std::optional<Results<D>> results_;
  StageCursor cursor_;
  typename Simulation<D>::Snapshot last_good_;
  long resumed_from_ = -1;
  bool releasing_ = false;
  std::optional<ThreadGovernor> governor_;
};

template <int D>
int run_scene(const Scene& scene, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const auto start = std::chrono::steady_clock::now();
  Run<D> run(scene, options);
  const std::string status = run.drive();
  auto& sim = run.sim();
  run.progress().finish();
  run.results().write_history();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_summary(run.results().dir(), scene, sim, seconds, status, run.resumed_from(),
                thread_report(run.governor()));
  if (!options.trace.empty()) write_trace(options.trace, sim.timer());
  if (options.figures) make_figures(run.results().dir(), options.quiet);
  if (!options.quiet) {
    print_phase_table(sim.timer(), seconds);
    std::printf("%ld steps, %.4g s simulated, %.3f ms/step; results in %s (%s)\n", sim.steps(),
                sim.time(), sim.steps() ? 1e3 * seconds / sim.steps() : 0.0,
                run.results().dir().c_str(), status.c_str());
  }
  return status.starts_with("numerical fault") ? 3 : 0;
}

template <int D>
int trial_scene(const Scene& scene, const RunOptions& options, std::uint64_t base_fingerprint,
                std::size_t stage) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const auto start = std::chrono::steady_clock::now();
  const fs::path from = stage_checkpoint_path(options.trial_from, stage);
  if (!fs::exists(from))
    throw InputError(from.string() + ": no end state of stage '" + scene.stages[stage].name +
                     "' (a run with --settled-end for that stage writes it)");
  Checkpoint<D> c = read_checkpoint<D>(from);
  if (c.scene_fingerprint != base_fingerprint)
    throw InputError(from.string() + ": written for another scene than " + scene.source +
                     " (or with other --set values)");
  Run<D> run(scene, options, std::move(c.state));
  // The limit the base run found for this stage's end (older folders: from the trial's start).
  TrialCriteria criteria = trial_criteria(scene);
  const StageNote note = read_stage_note(options.trial_from, stage);
  criteria.displacement_limit =
      note.limit ? note.limit->metres
                 : displacement_limit_for(criteria, run.sim().particles(), scene.spacing).metres;
  TrialJudge judge(std::move(criteria));
  const TrialVerdict verdict = run.drive_trial(judge);
  auto& sim = run.sim();
  run.progress().finish();
  run.results().frame(sim, "trial end");
  run.results().write_history();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream trial;
  trial.precision(10);
  trial << "{\"factor\": " << options.trial_factor
        << ", \"stage\": " << json_string(scene.stages[stage].name)
        << ", \"verdict\": " << json_string(verdict.failed ? "failed" : "stood")
        << ", \"reason\": " << json_string(verdict.reason)
        << ", \"largest_control_displacement\": " << judge.largest_displacement()
        << ", \"peak_kinetic_energy\": " << judge.peak_kinetic()
        << ", \"displacement_limit\": " << judge.criteria().displacement_limit
        << ", \"time_limit\": " << judge.criteria().time_limit << "}";
  write_summary(run.results().dir(), scene, sim, seconds, "done", -1, thread_report(run.governor()),
                trial.str());
  if (options.figures) make_figures(run.results().dir(), options.quiet);
  if (!options.quiet)
    std::printf("trial F = %.6g: %s (%s)\n", options.trial_factor,
                verdict.failed ? "failed" : "stood", verdict.reason.c_str());
  return 0;
}

template <int D>
int check_scene(const Scene& scene) {
  const auto t0 = std::chrono::steady_clock::now();
  Simulation<D> sim = build_simulation<D>(scene);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("scene %s (%s), %dD, dx = %g m, h = %g m (h/dx = %g)\n", scene.name.c_str(),
              scene.source.c_str(), D, scene.spacing, sim.kernel().h(), scene.smoothing_ratio);
  std::printf("effects:");
  for (auto e : sim.effects().names())
    std::printf(" %s", std::string(e).c_str());
  std::printf("\nfields:");
  for (Field f : sim.particles().enabled_fields())
    std::printf(" %s", std::string(info(f).name).c_str());
  std::printf("\nparticles: %d\n", sim.particles().size());
  std::map<std::pair<int, std::string>, long> counts;
  for (Index i = 0; i < sim.particles().size(); ++i)
    ++counts[{sim.particles().integer(Field::material)[i],
              role_name(static_cast<Role>(sim.particles().integer(Field::role)[i]))}];
  for (const auto& [key, n] : counts)
    std::printf("  %-14s %-16s %ld\n", scene.materials[key.first].name.c_str(), key.second.c_str(),
                n);
  for (const auto& m : sim.models())
    std::printf("material %s (model %s): E %.4g Pa, P-wave %.4g m/s, shear wave %.4g m/s\n",
                m.material().name.c_str(), std::string(m.info().name).c_str(),
                m.material().youngs_modulus, m.wave_speed(),
                std::sqrt(m.shear_modulus() / m.material().density));
  const double dt = sim.allowed_time_step();
  std::printf("time step: %.4g s\n", dt);
  for (const auto& w : fragile_setup_warnings(scene))
    std::printf("warning: %s\n", w.c_str());
  // The estimate's step time is measured as `--threads auto` measures it: a few steps at each
  // candidate count, the fastest kept, so that it holds under the load the run will meet.
  ThreadGovernor governor(omp_get_max_threads(), 5);
  while (governor.measurements().empty())
    governor.step(sim);
  const auto& measured = governor.measurements().back().median_step;
  const int chosen = governor.measurements().back().chose;
  const double per_step = measured.at(chosen);
  double total_steps = 0;
  for (const auto& s : scene.stages) {
    const double n = s.equilibrium > 0 ? static_cast<double>(s.max_steps)
                     : s.duration > 0  ? s.duration / dt
                                       : static_cast<double>(s.steps);
    total_steps += n;
    std::printf("stage %-20s %s%.0f steps%s\n", s.name.c_str(), s.equilibrium > 0 ? "at most " : "",
                n, s.damping ? " (damped)" : "");
  }
  std::printf("estimated wall time: %.0f s (%.2f ms/step on %d thread%s; setup %.2f s)\n",
              total_steps * per_step, 1e3 * per_step, chosen, chosen == 1 ? "" : "s", setup);
  const int most = governor.candidates().back();
  if (most > 1 && measured.at(most) > measured.at(1))
    std::printf(
        "note: the machine is busy: %d threads stepped slower than 1 (%.2f against %.2f "
        "ms/step); the estimate holds while the load does\n",
        most, 1e3 * measured.at(most), 1e3 * measured.at(1));
  return 0;
}

}  // namespace

int run(const Scene& scene, const RunOptions& options) {
  return scene.dimension == 2 ? run_scene<2>(scene, options) : run_scene<3>(scene, options);
}

int run_trial(const Scene& scene, const RunOptions& options, std::uint64_t base_fingerprint) {
  const std::size_t stage = stage_index(scene, options.trial_stage);
  return scene.dimension == 2 ? trial_scene<2>(scene, options, base_fingerprint, stage)
                              : trial_scene<3>(scene, options, base_fingerprint, stage);
}

std::size_t stage_index(const Scene& scene, const std::string& name) {
  for (std::size_t k = 0; k < scene.stages.size(); ++k)
    if (scene.stages[k].name == name) return k;
  std::string names;
  for (const auto& s : scene.stages)
    names += (names.empty() ? "'" : ", '") + s.name + "'";
  throw InputError(scene.source + ": no stage named '" + name + "' (its stages: " + names + ")");
}

fs::path stage_checkpoint_path(const fs::path& dir, std::size_t stage) {
  char name[48];
  std::snprintf(name, sizeof name, "stage_%02zu.ckpt", stage + 1);
  return dir / "stage_ends" / name;
}

fs::path stage_note_path(const fs::path& dir, std::size_t stage) {
  return fs::path(stage_checkpoint_path(dir, stage)).replace_extension(".txt");
}

StageNote read_stage_note(const fs::path& dir, std::size_t stage) {
  std::ifstream file(stage_note_path(dir, stage));
  if (!file) throw InputError(stage_note_path(dir, stage).string() + ": cannot be read");
  return parse_stage_note(std::string(std::istreambuf_iterator<char>(file), {}));
}

int check(const Scene& scene) {
  return scene.dimension == 2 ? check_scene<2>(scene) : check_scene<3>(scene);
}

}  // namespace iksph::app
