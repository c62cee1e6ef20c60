#pragma once
// SUNDIALS CVODE as a stepper: Adams (fixed-point iteration) or BDF (Newton, dense 4x4),
// one internal step per call, roots on the witness functions, dense output by CVodeGetDky.

#include <memory>

#include "gearilc/integrate/stepper.hpp"

namespace gearilc {

std::unique_ptr<Stepper> MakeCvodeStepper(const Numerics& numerics);

}  // namespace gearilc
