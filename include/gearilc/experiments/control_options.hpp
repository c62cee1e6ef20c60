#pragma once
// The force channel's options (Eq. 18): the feedback law u_fb on the DTE and the actuator
// between the commanded and the applied force. Plain structs the config holds; the channel
// itself is experiments/control.hpp.

#include <optional>
#include <vector>

#include "gearilc/model/invalid.hpp"

namespace gearilc {

enum class FeedbackLaw { kNone, kPd, kPid };

// u_fb = -(kp e + ki sum(e) / fs + kd (e_k - e_k-1) fs), e = DTE - x_bias in um, bounded
struct FeedbackOptions {
  FeedbackLaw law = FeedbackLaw::kNone;
  double kp_kN_per_um = 0.0;
  double ki_kN_per_um_s = 0.0;   // pid only
  double kd_kN_s_per_um = 0.0;
  double bound_kN = 1.0;         // |u_fb| <= bound; the integral stops growing at the bound
};

// what the held applied force of a sample is, of the lag's continuous output over it
enum class LagDiscretisation {
  kEndValue,      // its value at the end of the interval (leads the continuous lag by ~T/2)
  kIntervalMean,  // its mean over the interval (the impulse the plant receives is the lag's)
};

// commanded -> applied force, sample by sample: delay, then lag, then rate limit
struct ActuatorOptions {
  long delay_samples = 0;           // pure delay, in samples of the grid
  double bandwidth_Hz = 0.0;        // first-order lag corner; 0: none
  double rate_limit_kN_per_s = 0.0;  // |dF/dt| bound; 0: none
  LagDiscretisation discretisation = LagDiscretisation::kEndValue;

  bool ideal() const { return delay_samples == 0 && bandwidth_Hz == 0.0 && rate_limit_kN_per_s == 0.0; }
};

// one listed actuator beyond its place in the model (drivetrain.hpp, DrivetrainActuator): its
// dynamics and the bounds of its channel's input, in its own unit (kN on a line of action,
// N m on a body; its rate limit in that unit per second)
struct ActuatorChannelOptions {
  ActuatorOptions dynamics;
  double u_min_kN = -0.70, u_max_kN = 0.70, du_max_kN = 0.20;  // the learner's defaults (learning.u_*_kN)
  // A: the line-of-action defaults at the paper's pinion base radius (37.5 mm cos 20 deg =
  // 35.2 mm): 0.70 kN x 35.2 mm = 24.7 N m, 0.20 kN x 35.2 mm = 7.0 N m
  double u_min_N_m = -25.0, u_max_N_m = 25.0, du_max_N_m = 7.0;
};

struct ControlOptions {
  FeedbackOptions feedback;
  ActuatorOptions actuator;
  // one per drivetrain.actuators entry, in that order (empty with the default actuator, whose
  // dynamics are actuator above and whose bounds are learning.u_*_kN)
  std::vector<ActuatorChannelOptions> actuators;
  bool active() const { return feedback.law != FeedbackLaw::kNone || !actuator.ideal(); }
};

// the options' consistency (ranges are in the key table); the key and a sentence
std::optional<Invalid> CheckControl(const ControlOptions& control);

}  // namespace gearilc
