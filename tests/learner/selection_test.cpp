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
