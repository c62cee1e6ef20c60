#pragma once
// The CF-ILC update: Eq. 19 (raw candidate), Eq. 20 (filter, window, plateau DC removal,
// projections: the stored candidate), and lines 3-4 of Algorithm 1 (the executed input).

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "gearilc/learner/dc_removal.hpp"
#include "gearilc/learner/lowpass.hpp"
#include "gearilc/learner/options.hpp"
#include "gearilc/learner/projection.hpp"
#include "gearilc/learner/window.hpp"

namespace gearilc::learner {

// everything the update needs that does not change from trial to trial; a grid of no
// samples, a rate that is not positive and finite or a non-finite G_yu throw
// std::invalid_argument
struct UpdateOperators {
  UpdateOperators(const Options& o, std::size_t n, double fs, double G_yu_kN_per_um)
      : options(Checked(o, n, fs, G_yu_kN_per_um)),
        window(MakeWindow(n, fs, o.window_start_s, o.window_end_s, o.window_ramp_s)), lowpass(n, fs, o.cutoff_Hz),
        G_yu(G_yu_kN_per_um) {}
  Options options;
  Window window;
  LowPass lowpass;
  double G_yu;

 private:
  static const Options& Checked(const Options& o, std::size_t n, double fs, double G_yu) {
    auto bad = [](const char* name, double v, const char* need) {
      std::ostringstream os;
      os << "UpdateOperators: " << name << " is " << v << ", " << need;
      throw std::invalid_argument(os.str());
    };
    if (n == 0) bad("n", 0, "must be >= 1 (samples per trial)");
    if (!(std::isfinite(fs) && fs > 0.0)) bad("fs", fs, "must be a positive, finite rate in Hz");
    if (!std::isfinite(G_yu)) bad("G_yu_kN_per_um", G_yu, "must be finite");
    return o;
  }
};

// Eq. 19: u~ = q_f u_j - gamma_j w . (G_yu y_j)
inline std::vector<double> RawCandidate(const UpdateOperators& op, const std::vector<double>& u_kN,
                                        const std::vector<double>& y_um, double gamma) {
  std::vector<double> r(u_kN.size());
  for (std::size_t k = 0; k < r.size(); ++k)
    r[k] = op.options.q_f * u_kN[k] - gamma * op.window.w[k] * op.G_yu * y_um[k];
  return r;
}

// Eq. 20: u_cand = Pi_V Pi_U D_P (w . Q_lp(u~))
inline std::vector<double> StoredCandidate(const UpdateOperators& op, const std::vector<double>& raw) {
  std::vector<double> u = op.lowpass.Apply(raw);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] *= op.window.w[k];
  u = RemovePlateauMean(std::move(u), op.window.plateau);
  u = ProjectAmplitude(std::move(u), op.options.u_min_kN, op.options.u_max_kN);
  return ProjectIncrement(std::move(u), op.options.du_max_kN);
}

// Algorithm 1, lines 3-4: u_req = w . u_cand, u_exec = Pi_V Pi_U (u_req)
inline std::vector<double> ExecutedInput(const UpdateOperators& op, const std::vector<double>& u_cand) {
  std::vector<double> u(u_cand.size());
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = op.window.w[k] * u_cand[k];
  u = ProjectAmplitude(std::move(u), op.options.u_min_kN, op.options.u_max_kN);
  return ProjectIncrement(std::move(u), op.options.du_max_kN);
}

}  // namespace gearilc::learner
