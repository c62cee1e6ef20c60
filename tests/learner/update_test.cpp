// The CF-ILC update against an independent, hand-worked computation: Eq. 19 (raw
// candidate), Eq. 20 (filter, window, plateau DC removal, projections) and Algorithm 1
// lines 3-4 (the executed input is windowed once more, then projected).

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/learner/update.hpp"

using namespace gearilc::learner;

namespace {
// 11 samples at 10 Hz; the window's support is 0.2-0.8 s with 0.2 s ramps: w = 0, 0, 0,
// 0.5, 1, 1, 1, 0.5, 0, 0, 0 at t = 0 .. 1 s, plateau 0.4-0.6 s
Options Small() {
  Options o;
  o.q_f = 0.9;
  o.window_start_s = 0.2;
  o.window_end_s = 0.8;
  o.window_ramp_s = 0.2;
  o.cutoff_Hz = 100.0;  // above Nyquist (5 Hz): Q_lp passes everything
  o.u_min_kN = -1.0;
  o.u_max_kN = 1.0;
  o.du_max_kN = 10.0;
  return o;
}
}  // namespace

TEST_CASE("the window of the hand-worked case", "[learner][update]") {
  const UpdateOperators op(Small(), 11, 10.0, 0.25);
  const std::vector<double> w{0, 0, 0, 0.5, 1, 1, 1, 0.5, 0, 0, 0};
  for (std::size_t k = 0; k < 11; ++k) CHECK(op.window.w[k] == Approx(w[k]).margin(1e-12));
}

TEST_CASE("Eq. 19: u~ = q_f u - gamma w (G_yu y)", "[learner][update]") {
  const UpdateOperators op(Small(), 11, 10.0, 0.25);
  const std::vector<double> u(11, 0.1), y{0, 1, 2, 4, 4, 4, 4, 4, 2, 1, 0};
  const auto r = RawCandidate(op, u, y, 0.5);
  // hand: 0.9 * 0.1 - 0.5 * w * 0.25 * y
  CHECK(r[0] == Approx(0.09));
  CHECK(r[3] == Approx(0.09 - 0.5 * 0.5 * 0.25 * 4));
  CHECK(r[5] == Approx(0.09 - 0.5 * 1.0 * 0.25 * 4));
  CHECK(r[9] == Approx(0.09));
}

TEST_CASE("Eq. 20 and Algorithm 1 line 3: the stored candidate, then the executed input", "[learner][update]") {
  const UpdateOperators op(Small(), 11, 10.0, 0.25);
  std::vector<double> raw{0.3, 0.3, 0.3, 0.8, 0.6, 0.9, 0.3, 0.8, 0.3, 0.3, 0.3};
  const auto cand = StoredCandidate(op, raw);
  // by hand: w . raw = 0, 0, 0, 0.4, 0.6, 0.9, 0.3, 0.4, 0, 0, 0; plateau (k = 4..6) mean 0.6
  // removed there only: 0, 0, 0, 0.4, 0, 0.3, -0.3, 0.4, 0, 0, 0; inside the box, no step > 10
  const std::vector<double> expect{0, 0, 0, 0.4, 0.0, 0.3, -0.3, 0.4, 0, 0, 0};
  for (std::size_t k = 0; k < 11; ++k) CHECK(cand[k] == Approx(expect[k]).margin(1e-12));
  // the executed input is windowed a second time: on the ramps 0.5 x 0.4 = 0.2, not 0.4
  const auto exec = ExecutedInput(op, cand);
  CHECK(exec[3] == Approx(0.2).margin(1e-12));
  CHECK(exec[7] == Approx(0.2).margin(1e-12));
  CHECK(exec[5] == Approx(0.3).margin(1e-12));
}

TEST_CASE("the projections act last, in order Pi_U then Pi_V", "[learner][update]") {
  Options o = Small();
  o.u_max_kN = 0.35;
  o.du_max_kN = 0.25;
  const UpdateOperators op(o, 11, 10.0, 0.25);
  const std::vector<double> raw{0, 0, 0, 2, 2, 2, 2, 2, 0, 0, 0};
  const auto cand = StoredCandidate(op, raw);
  // w . raw = 0, 0, 0, 1, 2, 2, 2, 1, ...; D_P on k = 4..6 gives 0 there; Pi_U clips 1 -> 0.35;
  // Pi_V from the left: 0.25 at k = 3, then 0 at k = 4 (a step of 0.25), 0.25 at k = 7, 0 at k = 8
  const std::vector<double> expect{0, 0, 0, 0.25, 0, 0, 0, 0.25, 0, 0, 0};
  for (std::size_t k = 0; k < 11; ++k) CHECK(cand[k] == Approx(expect[k]).margin(1e-12));
}
