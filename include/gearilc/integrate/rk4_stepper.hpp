#pragma once
// Classical fixed-step RK4 as a stepper, the independent cross-check of CVODE: steps of
// rk4_step_s on a fine grid that divides the sampling period, so grid samples fall on step
// ends; dense output inside a step is a fresh RK4 step of that length from the step start
// (what the driver's bisection uses to isolate events). It locates no roots itself.

#include <memory>

#include "gearilc/integrate/stepper.hpp"

namespace gearilc {

std::unique_ptr<Stepper> MakeRk4Stepper(const Sampling& sampling, const Numerics& numerics);

}  // namespace gearilc
