#pragma once
// Internal: what both integrators share. The segment schedule (stage switches and input
// changes as stop times), the grid bookkeeping, event logging with the chattering guard,
// and the mode change at a located crossing.

#include <chrono>
#include <cmath>
#include <deque>
#include <sstream>
#include <vector>

#include "gearilc/integrate/integrator.hpp"

namespace gearilc::detail {

// one integration segment: grid samples k_begin .. k_end, one stage, one held input
struct Segment {
  long k_begin, k_end;
  int stage;
  double F_c_N;
};

// stop times: stage switches and every sample where the held input changes (every sample
// when an online controller decides the input)
std::vector<Segment> BuildSegments(const Task& task, const Sampling& sampling,
                                   const std::vector<double>& u_kN, bool every_sample = false);

// the trial being recorded
class TrialRecorder {
 public:
  TrialRecorder(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                const TrialInput& input);

  double GridTime(long k) const { return static_cast<double>(k) / fs_; }
  double InputForce(long k) const {
    return u_.empty() ? 0.0 : 1000.0 * u_[static_cast<std::size_t>(k)];
  }
  long next_sample() const { return static_cast<long>(result_.trace.size()); }

  // append grid sample k (must be the next one)
  void Emit(long k, const State& x, const Mode& mode) {
    result_.trace.Append(GridTime(k), x, plant_.Observe(x, mode, InputForce(k)));
  }

  // a crossing was located at t: change mode, log events, guard against chattering
  Mode HandleCrossing(double t, const State& x, const Mode& mode,
                      const std::array<bool, kNumSurfaces>& crossed);
  // at a segment start, make the mode agree with the state: a watched surface already on
  // its far side, or exactly on it and moving across (CVODE deactivates a root function
  // that is zero at t0 and would never report that crossing), is handled here, at t
  Mode Settle(double t, const State& x, Mode mode, int stage, const HeldInput& held);
  // an online controller's decision at sample k, written into the already emitted sample
  void PatchHeld(long k, const HeldInput& held) {
    result_.trace.F_c_N[static_cast<std::size_t>(k)] = held.F_c_N;
    result_.trace.a_ctrl_rad_per_s2[static_cast<std::size_t>(k)] = held.a_extra_rad_per_s2;
  }
  void LogStageSwitch(double t, const Mode& mode) {
    result_.events.push_back({t, EventKind::kStageSwitch, static_cast<int>(mode.flank)});
  }

  // crossings between two witness vectors for the watched directions
  static std::array<bool, kNumSurfaces> Crossed(const std::array<double, kNumSurfaces>& g0,
                                                const std::array<double, kNumSurfaces>& g1,
                                                const std::array<int, kNumSurfaces>& dir);
  static bool Any(const std::array<bool, kNumSurfaces>& c) {
    for (bool b : c) if (b) return true;
    return false;
  }

  SolverStats& stats() { return result_.stats; }
  TrialResult Finish();

 private:
  const Plant& plant_;
  const Numerics& numerics_;
  std::vector<double> u_;
  double fs_;
  long n_samples_;
  Flank last_flank_;
  std::deque<double> recent_;  // times of the latest events, for the chattering guard
  long n_events_ = 0;
  std::chrono::steady_clock::time_point start_;
  TrialResult result_;
};

}  // namespace gearilc::detail
