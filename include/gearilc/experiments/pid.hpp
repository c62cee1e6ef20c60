#pragma once
// Speed-channel PID comparators (section 3.5): sampled controllers on DTE feedback whose
// output is an acceleration added to the prescribed a_cmd, saturated at a prescribed bound.
// Traditional (positional) form with conditional integration against wind-up, and the
// incremental (velocity) form that accumulates increments into a saturated output.

#include <algorithm>
#include <cmath>

#include "gearilc/integrate/integrator.hpp"

namespace gearilc {

struct PidGains {
  double kp = 0.0;  // rad/s^2 per um of DTE error
  double ki = 0.0;  // rad/s^3 per um
  double kd = 0.0;  // rad/s per um
};

class SpeedPid : public OnlineController {
 public:
  enum class Form { kPositional, kIncremental };
  SpeedPid(Form form, const PidGains& g, double accel_bound_rad_per_s2, double x_bias_m, double fs)
      : form_(form), g_(g), bound_(accel_bound_rad_per_s2), x_bias_(x_bias_m), ts_(1.0 / fs) {}

  void Reset() override {
    e1_ = e2_ = integral_ = a_ = peak_ = 0.0;
    k_ = 0;
  }

  // e = -(x_rel - x_bias) in um: a positive DTE deviation asks for less speed (less load)
  void Act(long /*k*/, double /*t*/, const MeshState& x, HeldInput* held) override {
    const double e = -(x.x_rel_m - x_bias_) * 1e6;
    if (k_ == 0) {
      // no derivative kick at the first sample, and a bumpless start of the incremental
      // form from the proportional action (what the positional form outputs there)
      e1_ = e2_ = e;
      a_ = std::clamp(g_.kp * e, -bound_, bound_);
    }
    double a;
    if (form_ == Form::kPositional) {
      const double trial_int = integral_ + e * ts_;
      a = g_.kp * e + g_.ki * trial_int + g_.kd * (e - e1_) / ts_;
      const double sat = std::clamp(a, -bound_, bound_);
      if (sat == a) integral_ = trial_int;  // integrate only while unsaturated
      a = sat;
    } else {
      const double da = g_.kp * (e - e1_) + g_.ki * ts_ * e + g_.kd * (e - 2.0 * e1_ + e2_) / ts_;
      a = std::clamp(a_ + da, -bound_, bound_);
    }
    a_ = a;
    e2_ = e1_;
    e1_ = e;
    ++k_;
    peak_ = std::max(peak_, std::fabs(a));
    held->F_c_N = 0.0;
    held->a_extra_rad_per_s2 = a;
  }

  double peak_accel() const { return peak_; }
  double bound() const { return bound_; }

 private:
  Form form_;
  PidGains g_;
  double bound_, x_bias_, ts_;
  double e1_ = 0, e2_ = 0, integral_ = 0, a_ = 0, peak_ = 0;
  long k_ = 0;
};

}  // namespace gearilc
