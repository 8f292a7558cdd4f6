// The progress line of a run: rewritten in place on a terminal, a plain line every few
// seconds otherwise (logs, CI), silent with --quiet.
#pragma once

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace iksph::app {

struct ProgressState {
  std::string stage;
  int stage_number = 0, stage_count = 0;
  long step = 0;
  double time = 0;
  long failed = 0;
  double remaining_steps = -1;  // < 0: unknown (an equilibrium stage)
};

class Progress {
 public:
  // IKSPH_PROGRESS_SECONDS overrides the interval of the plain lines (5 s).
  explicit Progress(bool quiet)
      : quiet_(quiet), terminal_(::isatty(STDERR_FILENO)), start_(Clock::now()), last_(start_) {
    if (const char* s = std::getenv("IKSPH_PROGRESS_SECONDS")) plain_interval_ = std::atof(s);
  }

  // Counts the rate from now and `step` on: the set-up before the stages (a balanced start's
  // relaxation) and a resume's earlier steps are not the stepping's speed.
  void restart(long step) {
    start_ = Clock::now();
    base_step_ = step;
  }

  // Whether a line is due: callers skip gathering the state (an O(N) count) when not.
  bool due() const {
    if (quiet_) return false;
    const double since = std::chrono::duration<double>(Clock::now() - last_).count();
    return since >= (terminal_ ? 0.2 : plain_interval_);
  }

  void update(const ProgressState& s) {
    if (!due()) return;
    const auto now = Clock::now();
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? (s.step - base_step_) / elapsed : 0;
    char eta[32] = "?";
    if (s.remaining_steps >= 0 && rate > 0)
      std::snprintf(eta, sizeof eta, "%.0f s", s.remaining_steps / rate);
    std::fprintf(stderr,
                 "%s[stage %d/%d %s] step %ld  t = %.4g s  %.0f steps/s  ETA %s  failed %ld%s",
                 terminal_ ? "\r" : "", s.stage_number, s.stage_count, s.stage.c_str(), s.step,
                 s.time, rate, eta, s.failed, terminal_ ? "   " : "\n");
    dirty_ = terminal_;
  }

  // Ends the in-place line before other output.
  void finish() {
    if (dirty_) std::fputc('\n', stderr);
    dirty_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_, terminal_, dirty_ = false;
  double plain_interval_ = 5.0;
  Clock::time_point start_, last_;
  long base_step_ = 0;
};

}  // namespace iksph::app
