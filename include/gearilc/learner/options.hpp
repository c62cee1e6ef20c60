#pragma once
// CF-ILC settings (paper section 2.2, conventions page). Plain struct, defaulted to the
// nominal settings, a line of rationale each.

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "gearilc/model/params.hpp"

namespace gearilc {

struct LearningOptions {
  int trials = 10;              // learning trials after the baseline trial 0
  double q_f = 0.98;            // retention (forgetting) factor of Eq. 19
  double gamma0 = 0.012;        // initial learning gain gamma_0
  double gamma_up = 1.25;       // gain factor after an accepted trial
  double gamma_max = 0.2;       // cap on the gain
  double gamma_down = 0.5;      // gain factor after a rollback
  double window_start_s = 0.30;  // support of the raised-cosine window w
  double window_end_s = 1.95;
  double window_ramp_s = 0.05;   // raised-cosine ramp at each end; plateau between the ramps
  double cutoff_Hz = 650.0;      // Q_lp brick-wall cutoff: passes the first mesh band, not the second
  double u_min_kN = -0.70;       // Pi_U lower bound
  double u_max_kN = 0.70;        // Pi_U upper bound
  double du_max_kN = 0.20;       // Pi_V adjacent-sample increment bound
  double accept_loss_pp = 0.25;  // contact loss may grow by at most this many percentage points
  long accept_reengagements = 3;  // re-engagements may grow by at most this many
  double accept_peak_ratio = 1.05;  // window peak |F_mesh| may grow by at most this factor
  double noise_um = 0.0;         // white DTE-measurement noise amplitude (uniform +-, um)
  std::uint64_t noise_seed = 1;  // seed of the measurement noise
  double selection_rms_fraction = 0.9;  // trade-off candidates need S_RMS >= this x best S_RMS
  double epsilon = 1e-12;        // epsilon of Eq. 22
  bool rollback = true;          // false: the no-rollback comparator keeps every candidate

  std::optional<Invalid> Check(const Task& task) const {
    if (trials < 0) return Invalid{"learning.trials", "must be >= 0"};
    if (!(q_f >= 0.0 && q_f <= 1.0)) return Invalid{"learning.q_f", "must lie in [0, 1]"};
    if (!(gamma0 > 0.0)) return Invalid{"learning.gamma0", "must be positive"};
    if (!(gamma_up >= 1.0)) return Invalid{"learning.gamma_up", "must be >= 1"};
    if (!(gamma_max >= gamma0)) return Invalid{"learning.gamma_max", "must be >= learning.gamma0"};
    if (!(gamma_down > 0.0 && gamma_down <= 1.0))
      return Invalid{"learning.gamma_down", "must lie in (0, 1]"};
    if (!(window_start_s >= 0.0 && window_start_s < task.horizon_s))
      return Invalid{"learning.window_start_s", "the learning window lies outside the horizon"};
    if (!(window_end_s <= task.horizon_s && window_end_s > window_start_s))
      return Invalid{"learning.window_end_s", "must exceed learning.window_start_s and lie in the horizon"};
    if (!(window_ramp_s >= 0.0 && 2.0 * window_ramp_s < window_end_s - window_start_s))
      return Invalid{"learning.window_ramp_s", "the two ramps must fit inside the window"};
    if (!(cutoff_Hz > 0.0)) return Invalid{"learning.cutoff_Hz", "must be positive"};
    if (!(u_max_kN > u_min_kN)) return Invalid{"learning.u_max_kN", "must exceed learning.u_min_kN"};
    if (!(u_min_kN <= 0.0)) return Invalid{"learning.u_min_kN", "the amplitude box must contain 0"};
    if (!(u_max_kN >= 0.0)) return Invalid{"learning.u_max_kN", "the amplitude box must contain 0"};
    if (!(du_max_kN > 0.0)) return Invalid{"learning.du_max_kN", "must be positive"};
    if (!(accept_loss_pp >= 0.0)) return Invalid{"learning.accept_loss_pp", "must be >= 0"};
    if (accept_reengagements < 0) return Invalid{"learning.accept_reengagements", "must be >= 0"};
    if (!(accept_peak_ratio >= 1.0)) return Invalid{"learning.accept_peak_ratio", "must be >= 1"};
    if (!(noise_um >= 0.0)) return Invalid{"learning.noise_um", "must be >= 0"};
    if (!(selection_rms_fraction > 0.0 && selection_rms_fraction <= 1.0))
      return Invalid{"learning.selection_rms_fraction", "must lie in (0, 1]"};
    return std::nullopt;
  }
};

}  // namespace gearilc
