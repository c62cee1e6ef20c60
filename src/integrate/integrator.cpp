#include <algorithm>
#include <cstdio>

#include "gearilc/integrate/cvode_stepper.hpp"
#include "gearilc/integrate/rk4_stepper.hpp"
#include "gearilc/integrate/segment_driver.hpp"

namespace gearilc {

namespace {
std::string DescribeFailure(const std::string& what, double t, const State& x, const Mode& m) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s at t = %.9f s; state x_rel = %.9g um, v_rel = %.6g m/s, theta_avg = %.9g rad, "
                "omega_avg = %.9g rad/s; mode flank %+d%s%s",
                what.c_str(), t, x[0] * 1e6, x[1], x[2], x[3], static_cast<int>(m.flank),
                m.clipped ? " clipped" : "", m.floored ? " floored" : "");
  return buf;
}
}  // namespace

SolverFailure::SolverFailure(const std::string& what, double t_s, const State& x, const Mode& mode)
    : std::runtime_error(DescribeFailure(what, t_s, x, mode)), reason_(what), t_s_(t_s), x_(x), mode_(mode) {}

TrialResult SimulateTrial(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                          const TrialInput& input) {
  if (numerics.integrator == IntegratorKind::kRk4) return RunRk4(plant, sampling, numerics, input);
  return RunCvode(plant, sampling, numerics, input);
}

TrialResult RunCvode(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                     const TrialInput& input) {
  auto stepper = MakeCvodeStepper(numerics);
  return DriveTrial(plant, sampling, numerics, input, stepper.get(), numerics.zoh_split);
}

// RK4 steps on the sample grid in direct coordinates: the held input never splits a step
TrialResult RunRk4(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                   const TrialInput& input) {
  auto stepper = MakeRk4Stepper(sampling, numerics);
  return DriveTrial(plant, sampling, numerics, input, stepper.get(), false);
}

}  // namespace gearilc
