#pragma once
// Shared by the stepper tests: y'' = -w^2 y at 50 Hz as an OdeSystem, y(0) = 1, y'(0) = 0,
// so y = cos(w t); its one witness is y itself.

#include "gearilc/integrate/stepper.hpp"

namespace gearilc::testing {

struct Oscillator : OdeSystem {
  double w = 2.0 * 3.141592653589793 * 50.0;
  void Rhs(double, const State& y, State* d) const override { *d = {y[1], -w * w * y[0], 0.0, 0.0}; }
  void Witnesses(double, const State& y, PerSurface<double>* g) const override { g->values = {y[0], 1, 1, 1}; }
};

}  // namespace gearilc::testing
