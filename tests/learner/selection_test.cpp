// Representative selection on a hand-built table.

#include <catch2/catch.hpp>

#include "gearilc/learner/selection.hpp"

using namespace gearilc::learner;

TEST_CASE("improvement rates and scores follow Eq. 22-23", "[learner][selection]") {
  const Performance base{20.0, 1.5, 60.0, 6.0};
  const Performance p{18.0, 1.2, 57.0, 5.4};
  const auto s = Score(base, p, 1e-12);
  CHECK(s.I_dte_rms == Approx(10.0));
  CHECK(s.I_force_rms == Approx(20.0));
  CHECK(s.S_rms == Approx(15.0));
  CHECK(s.S_p2p == Approx(7.5));
  CHECK(s.J_mid == Approx(0.5 * (0.9 + 0.8) + 0.125 * (0.95 + 0.9)));
  CHECK(Improvement(0.0, 0.0, 1e-12) == 0.0);
}

TEST_CASE("selection picks the documented trials", "[learner][selection]") {
  // trial:            1     2     3     4     5
  // S_RMS:            5    18    19    20    17.5
  // S_P2P:            2     9     4     6     3
  // J_mid:          1.1   0.9  0.85   0.8   0.95
  // C_u:            0.1   0.3   0.6   0.9   0.2
  std::vector<int> trials{1, 2, 3, 4, 5};
  std::vector<Scores> s(5);
  const double srms[] = {5, 18, 19, 20, 17.5}, sp2p[] = {2, 9, 4, 6, 3}, jmid[] = {1.1, 0.9, 0.85, 0.8, 0.95},
               cu[] = {0.1, 0.3, 0.6, 0.9, 0.2};
  for (int i = 0; i < 5; ++i) s[i].S_rms = srms[i], s[i].S_p2p = sp2p[i], s[i].J_mid = jmid[i], s[i].C_u = cu[i];
  const auto sel = Select(trials, s, 0.9);
  CHECK(sel.performance == 4);  // min J_mid
  CHECK(sel.p2p == 2);          // max S_P2P
  // S_RMS >= 18 qualifies trials 2, 3, 4 (5 has 17.5 < 18); cheapest of them is 2
  CHECK(sel.tradeoff == 2);
  // nothing improves: every pick falls back to the baseline
  for (auto& x : s) x.S_rms = -1, x.S_p2p = -1, x.J_mid = 1.3;
  const auto none = Select(trials, s, 0.9);
  CHECK(none.performance == 0);
  CHECK(none.p2p == 0);
  CHECK(none.tradeoff == 0);
}

TEST_CASE("input cost is normalised by the maximum over the candidates", "[learner][selection]") {
  std::vector<Scores> s(3);
  s[0].u_hf_rms_kN = 1, s[0].jerk_rms_kN_per_s2 = 10;
  s[1].u_hf_rms_kN = 2, s[1].jerk_rms_kN_per_s2 = 5;
  s[2].u_hf_rms_kN = 4, s[2].jerk_rms_kN_per_s2 = 40;  // not a candidate
  NormaliseCost({&s[0], &s[1]}, {&s[0], &s[1], &s[2]});
  CHECK(s[0].C_u == Approx(0.6 * 0.5 + 0.4 * 1.0));
  CHECK(s[1].C_u == Approx(0.6 * 1.0 + 0.4 * 0.5));
  CHECK(s[2].C_u == Approx(0.6 * 2.0 + 0.4 * 4.0));
}

TEST_CASE("C_u's terms: u_HF is u minus its low-pass, the jerk a second difference", "[learner][selection]") {
  const std::size_t n = 2001;
  const double fs = 1e3;
  const LowPass lp(n, fs, 100.0);
  // a constant and a ramp pass the low-pass whole and have no second difference: both zero,
  // where RMS(u) or a first difference would not be
  std::vector<double> u(n);
  for (std::size_t k = 0; k < n; ++k) u[k] = 0.3 + 1e-4 * static_cast<double>(k);
  Scores s;
  InputQuality(u, lp, 1000, fs, &s);
  CHECK(s.jerk_rms_kN_per_s2 < 1e-6);
  // a 400 Hz tone of amplitude a: u_HF RMS = a / sqrt(2), jerk RMS = a w^2 ... sampled:
  // the second difference of sin is -4 sin^2(w / 2 fs) sin, so jerk RMS = fs^2 4 sin^2(pi f / fs) a / sqrt(2)
  // on a 0.3 kN offset, which the low-pass keeps and u_HF must not count
  const double a = 0.05, f = 400.0;
  for (std::size_t k = 0; k < n; ++k) u[k] = 0.3 + a * std::sin(2 * M_PI * f * static_cast<double>(k) / fs);
  InputQuality(u, lp, 1000, fs, &s);
  CHECK(s.u_hf_rms_kN == Approx(a / std::sqrt(2.0)).epsilon(2e-3));
  const double jerk = fs * fs * 4.0 * std::pow(std::sin(M_PI * f / fs), 2) * a / std::sqrt(2.0);
  CHECK(s.jerk_rms_kN_per_s2 == Approx(jerk).epsilon(2e-3));
  // and C_u weighs them 0.6 / 0.4 after normalising by the candidates' maxima
  Scores x = s, y = s;
  y.u_hf_rms_kN *= 0.5;
  y.jerk_rms_kN_per_s2 *= 0.25;
  NormaliseCost({&x, &y}, {&x, &y});
  CHECK(x.C_u == Approx(1.0));
  CHECK(y.C_u == Approx(0.6 * 0.5 + 0.4 * 0.25));
}
