#include "apps/iksph/safety.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "apps/iksph/child_runs.hpp"
#include "apps/iksph/results.hpp"
#include "apps/iksph/runner.hpp"
#include "apps/iksph/safety_trial.hpp"
#include "apps/iksph/strength_reduction.hpp"
#include "engine/core/error.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/scene/scene_parser.hpp"

namespace iksph::app {

namespace fs = std::filesystem;

namespace {

// What `--collect DIR` needs to take the search up again: the command line that began it.
constexpr const char* kRequestFile = "safety_request.txt";

std::string number_text(double v, int digits = 17) {
  char out[40];
  std::snprintf(out, sizeof out, "%.*g", digits, v);
  return out;
}

// One finished trial, as its summary.json tells it.
struct TrialRecord {
  double factor = 0;
  bool failed = false;
  std::string reason, folder;
  double displacement = 0, wall = 0;
};

// A search of one stage's factor: its trials' folders and what they found.
struct StageSearch {
  std::size_t stage = 0;
  std::string name;
  fs::path dir;
  FactorSearch search;
  std::vector<TrialRecord> trials;
  std::string start_state;                 // how the base run's settling of the stage's end ended
  std::optional<DisplacementLimit> limit;  // its trials' limit, as the base run found it
  // A stage end that does not come to rest at full strength within the time limit fails as a
  // trial at F = 1 would: its factor is below 1, and trials from a state still in motion would
  // judge that motion rather than the strength, so none are run.
  bool fails_at_full_strength() const { return start_state.starts_with("still moving"); }
};

// The trials of one stage live in DIR/<NN>_<stage>/F=<factor>.
fs::path stage_folder(const fs::path& dir, std::size_t stage, const std::string& name) {
  std::string safe = name;
  for (char& c : safe)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  char prefix[16];
  std::snprintf(prefix, sizeof prefix, "%02zu_", stage + 1);
  return dir / (prefix + safe);
}

fs::path trial_folder(const fs::path& stage_dir, double factor) {
  return stage_dir / ("F=" + number_text(factor, 6));
}

std::vector<std::string> common_arguments(const SafetyOptions& o) {
  std::vector<std::string> args{self_path().string(), "run", o.scene, "--quiet", "--no-figures"};
  for (const auto& s : o.overrides)
    args.insert(args.end(), {"--set", s});
  return args;
}

std::vector<std::string> base_arguments(const SafetyOptions& o, const fs::path& dir,
                                        const std::vector<StageSearch>& stages, int threads) {
  auto args = common_arguments(o);
  args.insert(args.end(), {"--out", (dir / "base").string(), "--stop-after", stages.back().name,
                           "--threads", std::to_string(threads)});
  for (const auto& s : stages)
    args.insert(args.end(), {"--settled-end", s.name});
  return args;
}

std::vector<std::string> trial_arguments(const SafetyOptions& o, const fs::path& dir,
                                         const StageSearch& s, double factor, int threads) {
  auto args = common_arguments(o);
  args.insert(args.end(), {"--out", trial_folder(s.dir, factor).string(), "--trial-from",
                           (dir / "base").string(), "--trial-stage", s.name, "--trial-factor",
                           number_text(factor), "--threads", std::to_string(threads)});
  return args;
}

// The trials of a stage already in its folder (an interrupted or a cluster's search).
void read_finished_trials(StageSearch& s) {
  std::error_code error;
  for (const auto& e : fs::directory_iterator(s.dir, error)) {
    const fs::path summary = e.path() / "summary.json";
    if (!e.is_directory() || !fs::exists(summary)) continue;
    const std::string json = read_text(summary);
    const std::string verdict = summary_value(json, "verdict");
    if (verdict.empty()) continue;
    TrialRecord t;
    t.factor = std::strtod(summary_value(json, "factor").c_str(), nullptr);
    t.failed = verdict == "failed";
    t.reason = summary_value(json, "reason");
    t.folder = e.path().string();
    t.displacement =
        std::strtod(summary_value(json, "largest_control_displacement").c_str(), nullptr);
    t.wall = std::strtod(summary_value(json, "wall_seconds").c_str(), nullptr);
    s.trials.push_back(t);
    s.search.record(t.factor, t.failed);
  }
  std::sort(s.trials.begin(), s.trials.end(),
            [](const TrialRecord& a, const TrialRecord& b) { return a.factor < b.factor; });
}

std::string bracket_text(const FactorSearch& search) {
  const double f = search.failed(), s = search.stood();
  std::string text = "[" + (s > 0 ? number_text(s, 5) : std::string("?")) + ", " +
                     (std::isfinite(f) ? number_text(f, 5) : std::string("?")) + "]";
  return text;
}

// The base run is reusable when it ran this very scene and left every chosen stage's end.
bool base_done(const fs::path& dir, const std::vector<StageSearch>& stages) {
  const fs::path base = dir / "base";
  if (!fs::exists(base / "summary.json")) return false;
  for (const auto& s : stages)
    if (!fs::exists(stage_checkpoint_path(base, s.stage))) return false;
  return true;
}

// A folder of another scene's search is refused rather than mixed with this one.
void check_folder(const fs::path& dir, const Scene& scene) {
  const fs::path resolved = dir / "base" / "scene.resolved.toml";
  if (fs::exists(resolved) && read_text(resolved) != resolved_scene_toml(scene))
    throw InputError(dir.string() +
                     " holds a safety search of another scene (or other --set "
                     "values); choose another --out or remove it");
}

void write_request(const SafetyOptions& o, const fs::path& dir) {
  AtomicFile file(dir / kRequestFile);
  file.stream() << o.scene << '\n';
  for (const auto& s : o.overrides)
    file.stream() << "--set\n" << s << '\n';
  for (const auto& s : o.stages)
    file.stream() << "--stage\n" << s << '\n';
  file.stream() << "--range\n"
                << number_text(o.low) << ',' << number_text(o.high) << "\n--tolerance\n"
                << number_text(o.tolerance) << "\n--jobs\n"
                << o.jobs << '\n';
  file.commit();
}

SafetyOptions read_request(const fs::path& dir, const SafetyOptions& collecting) {
  const fs::path file = dir / kRequestFile;
  if (!fs::exists(file))
    throw InputError(dir.string() + ": not a safety folder (no " + kRequestFile + ")");
  std::vector<std::string> args;
  std::istringstream in(read_text(file));
  for (std::string line; std::getline(in, line);)
    args.push_back(line);
  SafetyOptions o = parse_safety(args);
  o.out = dir.string();
  o.emit = collecting.emit.empty() ? "parallel" : collecting.emit;
  o.figures = collecting.figures;
  o.threads = collecting.threads;
  return o;
}

// Runs the jobs, at most `parallel` at once; returns how many failed to finish.
int run_jobs(const std::vector<std::vector<std::string>>& jobs, int parallel,
             const std::vector<std::string>& labels) {
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int failed = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      running[spawn(jobs[next])] = next;
      ++next;
    }
    int status = 0;
    const pid_t done = ::waitpid(-1, &status, 0);
    if (done < 0) break;
    if (exit_code(status) != 0) {
      ++failed;
      std::fprintf(stderr, "safety: %s did not finish (exit %d): %s\n",
                   labels[running[done]].c_str(), exit_code(status),
                   command_line(jobs[running[done]]).c_str());
    }
    running.erase(done);
  }
  return failed;
}

void write_safety_json(const fs::path& dir, const Scene& scene, const TrialCriteria& c,
                       const SafetyOptions& o, const std::vector<StageSearch>& stages,
                       double wall) {
  std::ostringstream j;
  j.precision(10);
  j << "{\n  \"scene\": " << json_string(scene.name)
    << ",\n  \"source\": " << json_string(scene.source) << ",\n  \"range\": [" << o.low << ", "
    << o.high << "],\n  \"tolerance\": " << o.tolerance
    << ",\n  \"criteria\": {\"displacement_limit\": "
    << (c.displacement_limit > 0 ? number_text(c.displacement_limit, 10) : "null")
    << ", \"equilibrium\": " << c.equilibrium << ", \"settle_time\": " << c.settle_time
    << ", \"time_limit\": " << c.time_limit
    << ", \"control\": " << (c.control.empty() ? "\"largest displacement\"" : "\"point\"")
    << "},\n  \"wall_seconds\": " << wall << ",\n  \"base_wall_seconds\": "
    << std::strtod(summary_value(read_text(dir / "base" / "summary.json"), "wall_seconds").c_str(),
                   nullptr)
    << ",\n  \"stages\": [";
  const char* sep = "\n";
  for (const auto& s : stages) {
    double trial_wall = 0;
    for (const auto& t : s.trials)
      trial_wall += t.wall;
    j << sep << "    {\"stage\": " << json_string(s.name);
    if (s.fails_at_full_strength())
      j << ", \"verdict\": \"fails at full strength\", \"factor\": null, \"bracket\": null";
    else
      j << ", \"verdict\": \"factor found\", \"factor\": " << s.search.estimate()
        << ", \"bracket\": [" << s.search.stood() << ", " << s.search.failed() << "]";
    j << ", \"inconsistent_trials\": " << s.search.inconsistent()
      << ", \"start_state\": " << json_string(s.start_state);
    if (s.limit)
      j << ", \"displacement_limit\": " << s.limit->metres
        << ", \"displacement_limit_basis\": " << json_string(s.limit->basis);
    j << ", \"trial_wall_seconds\": " << trial_wall << ",\n     \"trials\": [";
    const char* tsep = "";
    for (const auto& t : s.trials)
      j << tsep << "\n       {\"factor\": " << t.factor << ", \"verdict\": \""
        << (t.failed ? "failed" : "stood")
        << "\", \"largest_control_displacement\": " << t.displacement
        << ", \"wall_seconds\": " << t.wall
        << ", \"folder\": " << json_string(fs::relative(t.folder, dir).string())
        << ", \"reason\": " << json_string(t.reason) << "}",
          tsep = ",";
    j << "]}";
    sep = ",\n";
  }
  j << "\n  ]\n}\n";
  AtomicFile file(dir / "safety.json");
  file.stream() << j.str();
  file.commit();
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

SafetyOptions parse_safety(const std::vector<std::string>& args) {
  SafetyOptions o;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> const std::string& {
      if (k + 1 >= args.size()) throw InputError(a + ": needs a value");
      return args[++k];
    };
    auto number = [&](const std::string& text) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v))
        throw InputError(a + " " + text + ": expected a number");
      return v;
    };
    if (take_batch_option(args, k, o)) continue;
    if (a == "--stage") {
      o.stages.push_back(value());
    } else if (a == "--range") {
      const std::string v = value();
      const auto comma = v.find(',');
      if (comma == std::string::npos) throw InputError("--range " + v + ": expected LOW,HIGH");
      o.low = number(v.substr(0, comma));
      o.high = number(v.substr(comma + 1));
      if (!(o.low > 0) || !(o.high > o.low))
        throw InputError("--range " + v + ": expected 0 < LOW < HIGH");
    } else if (a == "--tolerance") {
      o.tolerance = number(value());
    } else {
      throw InputError("unknown option " + a);
    }
  }
  if (o.collect.empty() && o.scene.empty())
    throw InputError("safety needs a scene (or --collect DIR)");
  FactorSearch(o.low, o.high, o.tolerance);  // the range and the tolerance, checked now
  return o;
}

int safety(const SafetyOptions& given) {
  const auto start = std::chrono::steady_clock::now();
  const SafetyOptions o = given.collect.empty() ? given : read_request(given.collect, given);
  const bool running = o.emit.empty();
  // Everything that can be wrong with the request is found before anything runs.
  const Scene scene = parse_scene_file(o.scene, o.overrides);
  const TrialCriteria criteria = trial_criteria(scene);
  std::vector<std::string> stage_names = o.stages;
  if (stage_names.empty()) stage_names.push_back(scene.stages.back().name);
  const fs::path dir =
      o.out.empty() ? fs::path("results") / ("safety_" + scene.name) : fs::path(o.out);
  std::vector<StageSearch> stages;
  std::sort(stage_names.begin(), stage_names.end());
  stage_names.erase(std::unique(stage_names.begin(), stage_names.end()), stage_names.end());
  for (const auto& name : stage_names) {
    const std::size_t index = stage_index(scene, name);
    stages.push_back({index,
                      name,
                      stage_folder(dir, index, name),
                      FactorSearch(o.low, o.high, o.tolerance),
                      {},
                      {},
                      {}});
  }
  std::sort(stages.begin(), stages.end(),
            [](const StageSearch& a, const StageSearch& b) { return a.stage < b.stage; });
  check_folder(dir, scene);
  fs::create_directories(dir);
  write_request(o, dir);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = o.threads > 0 ? o.threads : std::max(1, cores / o.jobs);

  if (!base_done(dir, stages)) {
    const auto base = base_arguments(o, dir, stages, o.threads > 0 ? o.threads : cores);
    if (!running) {
      write_job_file(dir, "safety", o, {base});
      return 0;
    }
    std::printf("safety: the base run, through stage '%s', into %s\n", stages.back().name.c_str(),
                (dir / "base").c_str());
    std::fflush(stdout);
    if (run_jobs({base}, 1, {"the base run"}) != 0)
      throw InputError("the base run failed; its folder " + (dir / "base").string() +
                       " holds what it wrote");
  }
  for (auto& s : stages) {
    fs::create_directories(s.dir);
    const StageNote note = read_stage_note(dir / "base", s.stage);
    s.start_state = note.start_state;
    s.limit = note.limit;
    if (s.fails_at_full_strength()) {
      std::printf(
          "safety: stage '%s' fails at full strength, F < 1: it did not come to rest "
          "(%s); no trials from it\n",
          s.name.c_str(), s.start_state.c_str());
      continue;
    }
    read_finished_trials(s);
    if (!s.trials.empty())
      std::printf("safety: stage '%s': %zu finished trials found, bracket %s\n", s.name.c_str(),
                  s.trials.size(), bracket_text(s.search).c_str());
  }
  // Rounds of trials, every stage's next factors at once, until each search is done.
  for (;;) {
    std::vector<std::vector<std::string>> jobs;
    std::vector<std::string> labels;
    std::vector<std::pair<StageSearch*, double>> asked;
    for (auto& s : stages) {
      if (s.fails_at_full_strength()) continue;
      if (const auto problem = s.search.problem())
        throw InputError("stage '" + s.name + "': " + *problem + " (--range " +
                         number_text(o.low, 6) + "," + number_text(o.high, 6) + ")");
      for (double f : s.search.next(o.jobs)) {
        jobs.push_back(trial_arguments(o, dir, s, f, threads));
        labels.push_back("stage '" + s.name + "', F = " + number_text(f, 6));
        asked.emplace_back(&s, f);
      }
    }
    if (jobs.empty()) break;
    if (!running) {
      write_job_file(dir, "safety", o, jobs);
      return 0;
    }
    const int failed = run_jobs(jobs, o.jobs, labels);
    for (auto& s : stages) {
      if (s.fails_at_full_strength()) continue;
      const std::size_t before = s.trials.size();
      const bool asked_here =
          std::any_of(asked.begin(), asked.end(), [&](const auto& a) { return a.first == &s; });
      s.trials.clear();
      s.search = FactorSearch(o.low, o.high, o.tolerance);
      read_finished_trials(s);
      for (const auto& t : s.trials) {
        const bool new_one = std::any_of(asked.begin(), asked.end(), [&](const auto& a) {
          return a.first == &s && std::abs(a.second - t.factor) <= 1e-9 * t.factor;
        });
        if (new_one)
          std::printf("safety: stage '%s': F = %-8s %s; bracket %s (%s)\n", s.name.c_str(),
                      number_text(t.factor, 6).c_str(), t.failed ? "failed" : "stood ",
                      bracket_text(s.search).c_str(), t.reason.c_str());
      }
      if (asked_here && s.trials.size() == before && failed > 0)
        throw InputError("stage '" + s.name + "': trials did not finish; see the messages above");
    }
    std::fflush(stdout);
  }
  write_safety_json(dir, scene, criteria, o, stages, seconds_since(start));
  for (const auto& s : stages)
    if (s.fails_at_full_strength())
      std::printf("safety: stage '%s': fails at full strength, F < 1\n", s.name.c_str());
    else
      std::printf(
          "safety: stage '%s': F = %.4g (it stands at %.4g and fails at %.4g; %zu trials)\n",
          s.name.c_str(), s.search.estimate(), s.search.stood(), s.search.failed(),
          s.trials.size());
  std::printf("safety: %s\n", (dir / "safety.json").c_str());
  if (o.figures) draw_figures({"--safety", dir.string()});
  return 0;
}

}  // namespace iksph::app
