#include "gearilc/experiments/control.hpp"

#include <algorithm>
#include <cmath>

namespace gearilc {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

Actuator::Actuator(const ActuatorOptions& o, double fs)
    : o_(o),
      alpha_(o.bandwidth_Hz > 0.0 ? 1.0 - std::exp(-kTwoPi * o.bandwidth_Hz / fs) : 1.0),
      mean_factor_(o.bandwidth_Hz > 0.0 ? alpha_ / (kTwoPi * o.bandwidth_Hz / fs) : 1.0),
      max_step_N_(o.rate_limit_kN_per_s > 0.0 ? 1000.0 * o.rate_limit_kN_per_s / fs : 0.0) {
  Reset();
}

void Actuator::Reset() {
  line_.assign(static_cast<std::size_t>(o_.delay_samples), 0.0);
  head_ = 0;
  s_ = 0.0;
  y_ = 0.0;
}

double Actuator::Step(double u) {
  // the delay line: what was commanded delay_samples ago (zero before the trial)
  if (!line_.empty()) {
    const double out = line_[head_];
    line_[head_] = u;
    head_ = (head_ + 1) % line_.size();
    u = out;
  }
  double next = u;  // no lag: exactly the command
  if (o_.bandwidth_Hz > 0.0 && o_.discretisation == LagDiscretisation::kEndValue) {
    next = y_ + alpha_ * (u - y_);
  } else if (o_.bandwidth_Hz > 0.0) {
    next = u - (u - s_) * mean_factor_;  // the mean over the sample, from the state at its start
    s_ += alpha_ * (u - s_);
  }
  if (max_step_N_ > 0.0) next = std::clamp(next, y_ - max_step_N_, y_ + max_step_N_);
  y_ = next;
  return y_;
}

std::vector<double> Actuate(const ActuatorOptions& o, double fs, const std::vector<double>& u_kN) {
  if (o.ideal() || u_kN.empty()) return u_kN;
  Actuator a(o, fs);
  std::vector<double> out(u_kN.size());
  for (std::size_t k = 0; k < u_kN.size(); ++k) out[k] = a.Step(1000.0 * u_kN[k]) / 1000.0;
  return out;
}

ForceChannel::ForceChannel(const ControlOptions& o, double fs, double x_bias_m, std::vector<double> u_kN)
    : o_(o), fs_(fs), x_bias_m_(x_bias_m), u_kN_(std::move(u_kN)), actuator_(o.actuator, fs) {}

void ForceChannel::Reset() {
  actuator_.Reset();
  integral_ = 0.0;
  last_e_ = 0.0;
  first_ = true;
  commanded_.clear();
}

void ForceChannel::Act(long k, double, const MeshState& x, HeldInput* held) {
  const auto& f = o_.feedback;
  double u_fb = 0.0;
  if (f.law != FeedbackLaw::kNone) {
    const double e = (x.x_rel_m - x_bias_m_) * 1e6;  // the DTE the learner measures, um
    const double rate = first_ ? 0.0 : (e - last_e_) * fs_;
    const double p = f.kp_kN_per_um * e + f.kd_kN_s_per_um * rate;
    if (f.law == FeedbackLaw::kPid) {
      // anti-windup: the integral grows only while the output is inside its bound
      const double trial = integral_ + e / fs_;
      if (std::fabs(p + f.ki_kN_per_um_s * trial) <= f.bound_kN) integral_ = trial;
    }
    u_fb = std::clamp(-(p + (f.law == FeedbackLaw::kPid ? f.ki_kN_per_um_s * integral_ : 0.0)), -f.bound_kN,
                      f.bound_kN);
    last_e_ = e;
    first_ = false;
  }
  const double learned = u_kN_.empty() ? 0.0 : u_kN_[static_cast<std::size_t>(k)];
  const double command_N = 1000.0 * (learned + u_fb);
  commanded_.push_back(command_N);
  held->F_c_N = actuator_.Step(command_N);
  held->a_extra_rad_per_s2 = 0.0;
}

TrialResult SimulateWithChannel(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                                const ControlOptions& control, const TrialInput& input) {
  if (input.controller || !control.active()) return SimulateTrial(plant, sampling, numerics, input);
  if (control.feedback.law == FeedbackLaw::kNone) {
    // open loop: the applied sequence is known in advance, so the trial keeps its fast path
    TrialInput in = input;
    in.u_kN = Actuate(control.actuator, sampling.rate_Hz, input.u_kN);
    TrialResult r = SimulateTrial(plant, sampling, numerics, in);
    for (std::size_t k = 0; k < r.trace.F_cmd_N.size() && k < input.u_kN.size(); ++k)
      r.trace.F_cmd_N[k] = 1000.0 * input.u_kN[k];
    return r;
  }
  ForceChannel channel(control, sampling.rate_Hz, plant.x_bias_m(), input.u_kN);
  TrialInput in;
  in.x0 = input.x0;
  in.controller = &channel;
  TrialResult r = SimulateTrial(plant, sampling, numerics, in);
  r.trace.F_cmd_N = channel.commanded_N();
  // the last sample holds the last command, as F_c holds the last applied force
  if (!r.trace.F_cmd_N.empty()) r.trace.F_cmd_N.push_back(r.trace.F_cmd_N.back());
  return r;
}

std::optional<Invalid> CheckControl(const ControlOptions& c) {
  const auto& f = c.feedback;
  if (f.law == FeedbackLaw::kPd && f.ki_kN_per_um_s != 0.0)
    return Invalid{"control.ki_kN_per_um_s", "a pd law has no integral gain (choose control.feedback: pid)"};
  if (f.law != FeedbackLaw::kNone && f.kp_kN_per_um == 0.0 && f.kd_kN_s_per_um == 0.0 && f.ki_kN_per_um_s == 0.0)
    return Invalid{"control.kp_kN_per_um", "control.feedback is on but every gain is zero"};
  return std::nullopt;
}

}  // namespace gearilc
