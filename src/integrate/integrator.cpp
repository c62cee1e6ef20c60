#include <algorithm>
#include <cstdio>

#include "gearilc/integrate/cvode_stepper.hpp"
#include "gearilc/integrate/rk4_stepper.hpp"
#include "gearilc/integrate/segment_driver.hpp"

namespace gearilc {

namespace {
std::string DescribeFailure(const std::string& what, double t, const std::string& state_text) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " at t = %.9f s; ", t);
  return what + buf + state_text;
}

std::unique_ptr<Stepper> MakeCvode(const Sampling&, const Numerics& numerics) { return MakeCvodeStepper(numerics); }
}  // namespace

SolverFailure::SolverFailure(const std::string& what, double t_s, StateVector x, Modes modes, std::string state_text)
    : std::runtime_error(DescribeFailure(what, t_s, state_text)),
      reason_(what),
      t_s_(t_s),
      x_(std::move(x)),
      modes_(std::move(modes)),
      state_text_(std::move(state_text)) {}

std::vector<double> AbsoluteTolerances(const std::vector<CoordinateKind>& kinds, const Numerics& numerics) {
  std::vector<double> atol;
  for (CoordinateKind k : kinds) {
    switch (k) {
      case CoordinateKind::kLength:
        atol.push_back(numerics.atol_x_m);
        atol.push_back(numerics.atol_v_m_per_s);
        break;
      case CoordinateKind::kAngle:
        atol.push_back(numerics.atol_theta_rad);
        atol.push_back(numerics.atol_omega_rad_per_s);
        break;
      case CoordinateKind::kTwist:
        atol.push_back(numerics.atol_twist_rad);
        atol.push_back(numerics.atol_twist_rate_rad_per_s);
        break;
    }
  }
  return atol;
}

// in the order of IntegratorKind: CVODE integrates split coordinates when numerics.zoh_split
// asks; RK4 steps on the sample grid in direct coordinates, so the held input never splits a step
const std::vector<StepperEntry>& Steppers() {
  static const std::vector<StepperEntry> entries = {{"cvode", MakeCvode, true}, {"rk4", MakeRk4Stepper, false}};
  return entries;
}

TrialResult SimulateTrial(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                          const TrialInput& input) {
  const StepperEntry& e = Steppers().at(static_cast<std::size_t>(numerics.integrator));
  auto stepper = e.make(sampling, numerics);
  return DriveTrial(plant, sampling, numerics, input, stepper.get(), e.split && numerics.zoh_split);
}

TrialResult RunCvode(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                     const TrialInput& input) {
  Numerics n = numerics;
  n.integrator = IntegratorKind::kCvode;
  return SimulateTrial(plant, sampling, n, input);
}

TrialResult RunRk4(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                   const TrialInput& input) {
  Numerics n = numerics;
  n.integrator = IntegratorKind::kRk4;
  return SimulateTrial(plant, sampling, n, input);
}

}  // namespace gearilc
