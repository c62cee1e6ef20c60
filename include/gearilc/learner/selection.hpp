#pragma once
// Representative-trial selection (Eq. 22-24, docs/model.md): improvement rates against
// the baseline, the scores S_RMS, S_P2P, J_mid, the steady-window input cost C_u, and the
// performance-optimal, P2P-optimal and trade-off picks among the retained trials j >= 1.

#include <algorithm>
#include <cmath>
#include <vector>

#include "gearilc/learner/lowpass.hpp"

namespace gearilc::learner {

// the four window metrics the scores are built from
struct Performance {
  double dte_ac_rms_um = 0, force_ac_rms_kN = 0, dte_p2p_um = 0, force_p2p_kN = 0;
};

struct Scores {
  double I_dte_rms = 0, I_force_rms = 0, I_dte_p2p = 0, I_force_p2p = 0;  // Eq. 22, %
  double S_rms = 0, S_p2p = 0, J_mid = 0;                                  // Eq. 23
  double u_hf_rms_kN = 0;     // RMS over the steady window of u - Q_lp(u)
  double jerk_rms_kN_per_s2 = 0;  // RMS over the steady window of fs^2 * second difference of u
  double C_u = 0;             // Eq. 24, normalised over the selection candidates
};

// Eq. 22: I = 100 (M_0 - M_j) / max(|M_0|, eps)
inline double Improvement(double m0, double mj, double eps) {
  return 100.0 * (m0 - mj) / std::max(std::fabs(m0), eps);
}

inline Scores Score(const Performance& base, const Performance& p, double eps) {
  Scores s;
  s.I_dte_rms = Improvement(base.dte_ac_rms_um, p.dte_ac_rms_um, eps);
  s.I_force_rms = Improvement(base.force_ac_rms_kN, p.force_ac_rms_kN, eps);
  s.I_dte_p2p = Improvement(base.dte_p2p_um, p.dte_p2p_um, eps);
  s.I_force_p2p = Improvement(base.force_p2p_kN, p.force_p2p_kN, eps);
  s.S_rms = 0.5 * (s.I_dte_rms + s.I_force_rms);
  s.S_p2p = 0.5 * (s.I_dte_p2p + s.I_force_p2p);
  // R_M = M_j / M_0 = 1 - I_M / 100
  auto R = [](double I) { return 1.0 - I / 100.0; };
  s.J_mid = 0.50 * (R(s.I_dte_rms) + R(s.I_force_rms)) + 0.125 * (R(s.I_dte_p2p) + R(s.I_force_p2p));
  return s;
}

// steady-window input quality: u_HF RMS and jerk RMS of an executed input
inline void InputQuality(const std::vector<double>& u_kN, const LowPass& lp, std::size_t steady_begin,
                         double fs, Scores* s) {
  const std::vector<double> low = lp.Apply(u_kN);
  double hf = 0.0, jerk = 0.0;
  std::size_t n = 0;
  for (std::size_t k = std::max<std::size_t>(steady_begin, 2); k < u_kN.size(); ++k, ++n) {
    const double d = u_kN[k] - low[k];
    const double j = (u_kN[k] - 2.0 * u_kN[k - 1] + u_kN[k - 2]) * fs * fs;
    hf += d * d;
    jerk += j * j;
  }
  s->u_hf_rms_kN = n ? std::sqrt(hf / static_cast<double>(n)) : 0.0;
  s->jerk_rms_kN_per_s2 = n ? std::sqrt(jerk / static_cast<double>(n)) : 0.0;
}

// Eq. 24: each input measure normalised by its maximum over the selection candidates
// (basis); applied to every trial in all, so rejected trials are on the same scale
inline void NormaliseCost(const std::vector<Scores*>& basis, const std::vector<Scores*>& all) {
  double hf_max = 0.0, jerk_max = 0.0;
  for (const auto* s : basis) {
    hf_max = std::max(hf_max, s->u_hf_rms_kN);
    jerk_max = std::max(jerk_max, s->jerk_rms_kN_per_s2);
  }
  for (auto* s : all)
    s->C_u = 0.60 * (hf_max > 0 ? s->u_hf_rms_kN / hf_max : 0.0) +
             0.40 * (jerk_max > 0 ? s->jerk_rms_kN_per_s2 / jerk_max : 0.0);
}

// the three representative trials; 0 means the baseline (no retained trial qualifies)
struct Selection {
  int performance = 0;  // min J_mid
  int p2p = 0;          // max S_P2P
  int tradeoff = 0;     // min C_u among S_RMS >= fraction x best S_RMS
};

// trials: trial numbers of the candidates; scores: theirs, in the same order
inline Selection Select(const std::vector<int>& trials, const std::vector<Scores>& scores,
                        double rms_fraction) {
  Selection sel;
  double best_j = 1.25, best_p2p = 0.0, best_rms = 0.0;  // the baseline's own scores
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (scores[i].J_mid < best_j) best_j = scores[i].J_mid, sel.performance = trials[i];
    if (scores[i].S_p2p > best_p2p) best_p2p = scores[i].S_p2p, sel.p2p = trials[i];
    best_rms = std::max(best_rms, scores[i].S_rms);
  }
  if (best_rms > 0.0) {
    double best_c = 0.0;
    for (std::size_t i = 0; i < trials.size(); ++i) {
      if (scores[i].S_rms < rms_fraction * best_rms) continue;
      if (sel.tradeoff == 0 || scores[i].C_u < best_c) best_c = scores[i].C_u, sel.tradeoff = trials[i];
    }
  }
  return sel;
}

}  // namespace gearilc::learner
