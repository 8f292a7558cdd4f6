// Wall time per phase of a step, accumulated over a run, with an optional event trace.
#pragma once

#include <array>
#include <chrono>
#include <string_view>
#include <vector>

namespace iksph {

// failure: the failure mark's update (and the coupling's eta); plasticity: the plastic models'
// return maps; time_step: the global step from the CFL and force criteria; checks: the fault
// checks (finite values, motion, overlap).
enum class Phase : int {
  sort,
  cells,
  pairs,
  hourglass,
  update,
  failure,
  plasticity,
  boundaries,
  time_step,
  checks,
  output,
  count
};
inline constexpr int kPhaseCount = static_cast<int>(Phase::count);
inline constexpr std::array<std::string_view, kPhaseCount> kPhaseNames{
    "sort",       "cells",      "pairs",     "hourglass", "update", "failure",
    "plasticity", "boundaries", "time_step", "checks",    "output"};

struct TraceEvent {
  Phase phase;
  double start_us;
  double duration_us;
};

class PhaseTimer {
 public:
  using Clock = std::chrono::steady_clock;

  class Scope {
   public:
    Scope(PhaseTimer& timer, Phase phase) : timer_(timer), phase_(phase), start_(Clock::now()) {}
    ~Scope() { timer_.add(phase_, start_, Clock::now()); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimer& timer_;
    Phase phase_;
    Clock::time_point start_;
  };

  Scope measure(Phase phase) { return Scope(*this, phase); }
  double seconds(Phase phase) const { return seconds_[static_cast<int>(phase)]; }
  double total_seconds() const {
    double total = 0;
    for (double s : seconds_)
      total += s;
    return total;
  }
  void record_trace(bool on) { tracing_ = on; }
  const std::vector<TraceEvent>& trace() const { return trace_; }

  void add(Phase phase, Clock::time_point start, Clock::time_point end) {
    const double s = std::chrono::duration<double>(end - start).count();
    seconds_[static_cast<int>(phase)] += s;
    if (tracing_)
      trace_.push_back(
          {phase, std::chrono::duration<double, std::micro>(start - origin_).count(), s * 1e6});
  }

 private:
  std::array<double, kPhaseCount> seconds_{};
  bool tracing_ = false;
  std::vector<TraceEvent> trace_;
  Clock::time_point origin_ = Clock::now();
};

}  // namespace iksph
