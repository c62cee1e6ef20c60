#pragma once
// Shared by the stepper tests: y'' = -w^2 y at 50 Hz as an OdeSystem, y(0) = 1, y'(0) = 0,
// so y = cos(w t); its one witness is y itself.

#include "gearilc/integrate/stepper.hpp"

namespace gearilc::testing {

struct Oscillator : OdeSystem {
  double w = 2.0 * 3.141592653589793 * 50.0;
  std::size_t size() const override { return 4; }
  std::size_t witness_count() const override { return 4; }
  std::vector<CoordinateKind> Kinds() const override { return {CoordinateKind::kLength, CoordinateKind::kAngle}; }
  void Rhs(double, std::span<const double> y, std::span<double> d) const override {
    d[0] = y[1], d[1] = -w * w * y[0], d[2] = 0.0, d[3] = 0.0;
  }
  void Witnesses(double, std::span<const double> y, std::span<double> g) const override {
    g[0] = y[0], g[1] = 1, g[2] = 1, g[3] = 1;
  }
};
// the initial state y = 1, y' = 0 and no witness armed
inline const StateVector kOscStart{1.0, 0.0, 0.0, 0.0};
inline const std::vector<Direction> kNoDirections(4, Direction::kInactive);

}  // namespace gearilc::testing
