#pragma once
// Settings of the experiments that compose the plant and the learner: the DTE measurement
// noise of a learning run, the --check repeat, the perturbation batch and the speed-channel
// comparators. Plain structs; their ranges live in the config key table.

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "gearilc/model/invalid.hpp"

namespace gearilc {

// white noise on the DTE feedback the learner sees (not on the plant)
struct NoiseOptions {
  double amplitude_um = 0.0;  // uniform in +-amplitude; 0: off
  std::uint64_t seed = 1;     // stream seed; trial j draws from the stream (seed, j)
};

// trial-to-trial variation of the task: on a rig the speed profile is not repeated exactly.
// Trial j (0: the baseline) scales each speed level and stage time by its own factor
// 1 + speed_sigma N(0, 1) drawn from the stream (seed, j), the times kept on the grid and in
// order; 0: the paper's identically repeated task
struct TaskVariation {
  double speed_sigma = 0.0;
  std::uint64_t seed = 1;
  bool on() const { return speed_sigma > 0.0; }
};

// what the learner's record and input are indexed by: the time sample (the paper), or the
// drive's rigid angle (the mesh phase is proportional to it), mapped to each trial's time
// with that trial's angle so the learned input follows the mesh when the speed varies
enum class LearningDomain { kTime, kAngle };

// convergence check settings for --check
struct CheckOptions {
  double tighten_factor = 10.0;    // tolerances divided by this for the repeat
  double rel_threshold = 0.002;    // a metric whose relative change is below this is converged
};

// the perturbation batch (section 3.6): one relative spread per factor group. The paper gives
// no numbers, only that damping, load and resistance get wider spreads; these defaults and
// their reasons are in the key table (docs/config.md).
struct PerturbOptions {
  double sigma_stiffness = 0.05;   // k_m and TVMS amplitudes: well identified from tooth geometry
  double sigma_speed = 0.05;       // omega_h and omega_l: the duty cycle's spread
  double sigma_resistance = 0.20;  // C_v and C_a: lumped, weakly identified (wider, as the paper says)
  double sigma_backlash = 0.10;    // b_half: a tolerance-class spread
  double sigma_damping = 0.20;     // c_m: lumped, weakly identified (wider)
  double sigma_load = 0.20;        // F_static: operating load (wider)
  double sigma_te = 0.10;          // e_a: manufacturing error amplitude
  double sigma_inertia_pinion = 0.03;  // J_p: from mass properties
  double sigma_inertia_gear = 0.03;    // J_g
  double spread_scale = 1.0;       // multiplies every physical spread above (docs/paper-fit.md)
  // the control groups ("positive physical and control parameter groups were scaled", Sec. 3.6)
  double sigma_gain = 0.10;        // gamma_0 and gamma_max together
  double sigma_retention = 0.10;   // the forgetting 1 - q_f (q_f stays in (0, 1])
  double sigma_cutoff = 0.10;      // f_c of Q_lp
  double sigma_bounds = 0.10;      // u_min, u_max and du_max together
  double noise_scale_um = 0.10;    // DTE-feedback noise amplitude = scale x |N(0, 1)|, um
  double factor_floor = 0.05;      // f_p = max(1 + sigma_p xi, floor), section 3.6
  std::uint64_t seed = 2026;       // default batch seed (--seed overrides)

  // what the draws need to be defined (the keys' own ranges, and their sanity bounds, are
  // the key table's): every spread finite and >= 0, the floor in (0, 1], so every factor is
  // positive
  std::optional<Invalid> Check() const {
    const std::pair<const char*, double> spreads[] = {
        {"sigma_stiffness", sigma_stiffness}, {"sigma_speed", sigma_speed}, {"sigma_resistance", sigma_resistance},
        {"sigma_backlash", sigma_backlash}, {"sigma_damping", sigma_damping}, {"sigma_load", sigma_load},
        {"sigma_te", sigma_te}, {"sigma_inertia_pinion", sigma_inertia_pinion},
        {"sigma_inertia_gear", sigma_inertia_gear}, {"spread_scale", spread_scale}, {"sigma_gain", sigma_gain},
        {"sigma_retention", sigma_retention}, {"sigma_cutoff", sigma_cutoff}, {"sigma_bounds", sigma_bounds},
        {"noise_scale_um", noise_scale_um}};
    for (const auto& [name, v] : spreads)
      if (!(std::isfinite(v) && v >= 0.0)) return Invalid{std::string("perturb.") + name, "must be finite and >= 0"};
    if (!(factor_floor > 0.0 && factor_floor <= 1.0))
      return Invalid{"perturb.factor_floor", "must lie in (0, 1]: every factor stays positive"};
    return std::nullopt;
  }
};

// the speed-channel comparators of section 3.5 (gearsim compare)
struct CompareOptions {
  double accel_bound_rad_per_s2 = 20.0;  // |a_pid| bound: ~10 % of the run-up a_cmd (209 rad/s^2)
  double pid_kp = 0.2, pid_ki = 2.0, pid_kd = 1.0e-4;   // positional PID gains (rad/s^2 per um, ...)
  double ipid_kp = 0.1, ipid_ki = 5.0, ipid_kd = 0.5e-4;  // incremental PID gains (a separate tuning)

  // what the comparators need to be defined (the ranges are the key table's): a positive
  // finite bound, finite gains
  std::optional<Invalid> Check() const {
    if (!(std::isfinite(accel_bound_rad_per_s2) && accel_bound_rad_per_s2 > 0.0))
      return Invalid{"compare.accel_bound_rad_per_s2", "the PIDs' acceleration bound must be positive and finite"};
    for (double g : {pid_kp, pid_ki, pid_kd, ipid_kp, ipid_ki, ipid_kd})
      if (!std::isfinite(g)) return Invalid{"compare", "every PID gain must be finite"};
    return std::nullopt;
  }
};

}  // namespace gearilc
