#pragma once
// The segment driver: integrates one trial of the hybrid plant with any Stepper, the split
// Drake makes between its Simulator and an integrator. It owns the trial's schedule (stage
// switches and input changes as stop times), the contact mode and its named witnesses,
// the settle step at a restart, the held input and the online controller, event isolation
// for steppers that do not locate roots, event logging with the chattering guard, sample
// emission on the grid, and the step budget.

#include <deque>
#include <array>
#include <vector>

#include "gearilc/integrate/input_response.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/integrate/stepper.hpp"

namespace gearilc {

// one integration segment between two stop times: one piece of the task, one held input,
// one value of the stepwise disturbance; its ends are grid samples or, for a task breakpoint
// or a disturbance edge between samples, times of their own
struct Segment {
  double t_begin_s, t_end_s;
  long k_begin;        // the grid sample at t_begin_s, or -1 between samples
  long k_end;          // the grid sample at t_end_s, or -1 between samples
  long k_last_inside;  // the last grid sample before t_end_s
  int stage;           // the task piece (Task::Segments)
  double F_c_N;        // the held input (direct coordinates)
  double F_dist_N;     // the stepwise part of F_dist
  std::array<double, kMaxInputs - 1> more{};  // the further actuators' held inputs, SI
};

// stop times: the task's breakpoints, the disturbance's edges and table rows, and every
// sample where the held input changes (every sample when an online controller decides the
// input); a stop within 1e-9 samples of a grid sample is that sample
std::vector<Segment> BuildSegments(const HybridSystem& plant, const Sampling& sampling, const std::vector<double>& u_kN,
                                   bool every_sample = false, const std::vector<std::vector<double>>& more = {});

// crossings between two witness vectors for the watched directions (one entry per witness)
std::vector<char> Crossed(std::span<const double> g0, std::span<const double> g1, std::span<const Direction> dir);

// integrate one trial; split: integrate z = x - x_c for a held input (input_response.hpp)
TrialResult DriveTrial(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                       const TrialInput& input, Stepper* stepper, bool split);

}  // namespace gearilc
