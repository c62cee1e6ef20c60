#pragma once
// The line-of-action force channel between the learner and the plant (Eq. 18): an online
// feedback term u_fb on the DTE added to the learned input, and the actuator that turns the
// commanded force into the applied one (a pure delay, a first-order lag, a rate limit). The
// learner keeps learning on what it commanded; the plant gets what the actuator delivers.
// Both work in discrete time at the sampling rate, where the input is held (zero-order hold).

#include <optional>
#include <vector>

#include "gearilc/experiments/control_options.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/model/params.hpp"

namespace gearilc {

// the actuator as a discrete filter. The lag 1 / (1 + s / a), a = 2 pi f_b, driven by the held
// command u_k over [t_k, t_k + T): its continuous state runs s_k+1 = s_k + alpha (u_k - s_k),
// alpha = 1 - exp(-a T), exactly; the force applied over the sample is s_k+1 (end_value, the
// default: y_k = y_k-1 + alpha (u_k - y_k-1)) or the state's mean over the interval,
// u_k - (u_k - s_k) alpha / (a T) (interval_mean)
class Actuator {
 public:
  Actuator(const ActuatorOptions& options, double rate_Hz);
  void Reset();
  double Step(double command_N);  // one sample: the force applied over it

 private:
  ActuatorOptions o_;
  double alpha_, mean_factor_, max_step_N_;
  std::vector<double> line_;  // the delay line
  std::size_t head_ = 0;
  double s_ = 0.0;  // the lag's continuous state at the start of the sample
  double y_ = 0.0;  // the force applied over the last sample
};

// the applied force sequence of a commanded one (an input given in advance), kN
std::vector<double> Actuate(const ActuatorOptions& options, double rate_Hz, const std::vector<double>& u_kN);

// the force channel as an online controller: learned input + u_fb, through the actuator
class ForceChannel : public OnlineController {
 public:
  ForceChannel(const ControlOptions& options, double rate_Hz, double x_bias_m, std::vector<double> u_kN);
  void Reset() override;
  void Act(long k, double t_s, const MeshState& x, HeldInput* held) override;
  // what was commanded at each sample (learned + feedback), N
  const std::vector<double>& commanded_N() const { return commanded_; }

 private:
  ControlOptions o_;
  double fs_, x_bias_m_;
  std::vector<double> u_kN_;
  Actuator actuator_;
  double integral_ = 0.0, last_e_ = 0.0;
  bool first_ = true;
  std::vector<double> commanded_;
};

// the same trial with the configured force channel: the input given in advance is the
// commanded one; the result's trace carries the commanded force beside the applied one
TrialResult SimulateWithChannel(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                                const ControlOptions& control, const TrialInput& input);

}  // namespace gearilc
