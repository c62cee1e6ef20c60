#pragma once
// The segment driver: integrates one trial of the hybrid plant with any Stepper, the split
// Drake makes between its Simulator and an integrator. It owns the trial's schedule (stage
// switches and input changes as stop times), the contact mode and its named witnesses,
// the settle step at a restart, the held input and the online controller, event isolation
// for steppers that do not locate roots, event logging with the chattering guard, sample
// emission on the grid, and the step budget.

#include <deque>
#include <vector>

#include "gearilc/integrate/input_response.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/integrate/stepper.hpp"

namespace gearilc {

// one integration segment: grid samples k_begin .. k_end, one stage, one held input
struct Segment {
  long k_begin, k_end;
  int stage;
  double F_c_N;
};

// stop times: stage switches and every sample where the held input changes (every sample
// when an online controller decides the input)
std::vector<Segment> BuildSegments(const Task& task, const Sampling& sampling, const std::vector<double>& u_kN,
                                   bool every_sample = false);

// crossings between two witness vectors for the watched directions
Crossings Crossed(const PerSurface<double>& g0, const PerSurface<double>& g1, const PerSurface<Direction>& dir);

// integrate one trial; split: integrate z = x - x_c for a held input (input_response.hpp)
TrialResult DriveTrial(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                       const TrialInput& input, Stepper* stepper, bool split);

}  // namespace gearilc
