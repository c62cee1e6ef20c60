// The multi-channel learner against hand-worked cases and against the single-channel
// supervisor: the gains of each coordination, the joint projection on a 2-channel case solved
// by hand, joint acceptance over every mesh, and one channel on one mesh bit for bit the
// single-channel learner.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/learner/multichannel.hpp"

using namespace gearilc::learner;

TEST_CASE("parallel gains are each channel's 1 / H on its own mesh; joint gains invert H", "[multichannel]") {
  const Matrix H = {{4.0, 1.0}, {2.0, 3.0}};  // 2 meshes x 2 channels
  const Matrix P = ChannelGains(H, {0, 1}, Coordination::kParallel, 0.0);
  CHECK(P[0][0] == 0.25);
  CHECK(P[0][1] == 0.0);
  CHECK(P[1][0] == 0.0);
  CHECK(P[1][1] == Approx(1.0 / 3.0).epsilon(1e-15));
  // lambda = 0: G = H^-1 = [[3, -1], [-2, 4]] / 10
  const Matrix J = ChannelGains(H, {0, 1}, Coordination::kJoint, 0.0);
  CHECK(J[0][0] == Approx(0.3).epsilon(1e-13));
  CHECK(J[0][1] == Approx(-0.1).epsilon(1e-13));
  CHECK(J[1][0] == Approx(-0.2).epsilon(1e-13));
  CHECK(J[1][1] == Approx(0.4).epsilon(1e-13));
  // one channel on two meshes (a motor torque): least squares, H' / (H' H + lambda)
  const Matrix one = ChannelGains({{2.0}, {1.0}}, {0}, Coordination::kJoint, 0.25);  // lambda = 0.25 x 5
  CHECK(one[0][0] == Approx(2.0 / 6.25).epsilon(1e-14));
  CHECK(one[0][1] == Approx(1.0 / 6.25).epsilon(1e-14));
  CHECK_THROWS_AS(ChannelGains({{0.0, 1.0}, {1.0, 0.0}}, {0, 1}, Coordination::kParallel, 0.0), std::invalid_argument);
}

TEST_CASE("the joint projection on a hand-worked two-channel case", "[multichannel]") {
  // min (v - t)' Q (v - t), Q = [[2, 1], [1, 2]], in [-1, 1]^2. t = (1.5, -0.2): v1 = 1 on its
  // bound; v2 = t2 - Q21 (v1 - t1) / Q22 = -0.2 + 0.5 / 2 = 0.05, inside; the multiplier of v1,
  // -(2 (1 - 1.5) + 1 (0.05 + 0.2)) = 0.75 >= 0 at the upper bound: the KKT point. Clamping each
  // channel alone would give (1, -0.2).
  const Matrix Q = {{2.0, 1.0}, {1.0, 2.0}};
  const auto v = BoxProjection(Q, {1.5, -0.2}, {-1.0, -1.0}, {1.0, 1.0});
  CHECK(v[0] == 1.0);
  CHECK(v[1] == Approx(0.05).margin(1e-14));
  // both beyond their upper bounds in the direction Q pulls: both on their bounds
  const auto w = BoxProjection(Q, {1.5, 1.5}, {-1.0, -1.0}, {1.0, 1.0});
  CHECK(w[0] == 1.0);
  CHECK(w[1] == 1.0);
  // inside the box: the target itself
  const auto u = BoxProjection(Q, {0.3, -0.4}, {-1.0, -1.0}, {1.0, 1.0});
  CHECK(u[0] == Approx(0.3).margin(1e-15));
  CHECK(u[1] == Approx(-0.4).margin(1e-15));
}

TEST_CASE("the joint projection holds every channel's increment bound, and with a diagonal metric it is Pi_V Pi_U", "[multichannel]") {
  Options o;
  o.window_start_s = 0.0;
  o.window_end_s = 0.009;
  o.window_ramp_s = 0.0;
  const std::size_t n = 10;
  const Matrix H = {{1.0, 0.0}, {0.0, 2.0}};  // decoupled: a diagonal metric
  MultiOperators joint(o, {{-1.0, 1.0, 0.3}, {-0.5, 0.5, 0.2}}, {0, 1}, H, Coordination::kJoint, 0.0, n, 1000.0);
  MultiOperators parallel(o, {{-1.0, 1.0, 0.3}, {-0.5, 0.5, 0.2}}, {0, 1}, H, Coordination::kParallel, 0.0, n, 1000.0);
  Signals u = {{0.0, 2.0, 2.0, -2.0, 0.1, 0.1, 0.9, 0.9, -0.9, 0.0}, {0.0, -1.0, 1.0, 1.0, 0.0, 0.3, 0.3, -0.6, 0.0, 0.0}};
  const Signals a = ProjectChannels(joint, u), b = ProjectChannels(parallel, u);
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t k = 0; k < n; ++k) CHECK(a[c][k] == Approx(b[c][k]).margin(1e-15));
  // coupled: every bound still holds
  MultiOperators coupled(o, {{-1.0, 1.0, 0.3}, {-0.5, 0.5, 0.2}}, {0, 1}, {{1.0, 0.8}, {0.8, 1.0}}, Coordination::kJoint,
                         0.0, n, 1000.0);
  const Signals p = ProjectChannels(coupled, u);
  for (std::size_t k = 0; k < n; ++k) {
    CHECK(std::fabs(p[0][k]) <= 1.0 + 1e-15);
    CHECK(std::fabs(p[1][k]) <= 0.5 + 1e-15);
    if (k > 0) {
      CHECK(std::fabs(p[0][k] - p[0][k - 1]) <= 0.3 + 1e-12);
      CHECK(std::fabs(p[1][k] - p[1][k - 1]) <= 0.2 + 1e-12);
    }
  }
}

TEST_CASE("joint acceptance rejects a trial that helps one mesh and breaks another", "[multichannel]") {
  Options o;
  o.window_start_s = 0.002;
  o.window_end_s = 0.018;
  o.window_ramp_s = 0.002;
  o.cutoff_Hz = 400.0;
  const std::size_t n = 21;
  MultiSupervisor sup(MultiOperators(o, {{-0.7, 0.7, 0.2}, {-0.7, 0.7, 0.2}}, {0, 1}, {{4.0, 1.0}, {1.0, 4.0}},
                                     Coordination::kJoint, 1e-3, n, 1000.0),
                      {"stage1", "stage2"}, {"loa1", "loa2"});
  Signals y(2, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) y[0][k] = 3.0 * std::sin(0.7 * k), y[1][k] = 2.0 * std::cos(0.5 * k);
  sup.Start(y, {{2.0, 4, 1.0}, {3.0, 5, 2.0}});
  const Signals first = sup.Propose();
  // stage1 better in every measure, stage2's contact loss up by 0.5 pp (> 0.25)
  const MultiDecision d = sup.Report(y, {{1.0, 2, 0.9}, {3.5, 5, 2.0}});
  CHECK_FALSE(d.safe);
  CHECK_FALSE(d.retained);
  REQUIRE(d.failed.size() == 1);
  CHECK(d.failed[0] == "stage2.contact_loss");
  CHECK(d.meshes_failed == std::vector<int>{1});
  CHECK(d.gamma_next == Approx(0.5 * o.gamma0));
  for (const auto& u : sup.retained_inputs())
    for (double v : u) CHECK(v == 0.0);  // rolled back to the baseline's u = 0
  // the same trial within both meshes' limits is retained
  const Signals second = sup.Propose();
  const MultiDecision e = sup.Report(y, {{1.0, 2, 0.9}, {3.1, 6, 2.05}});
  CHECK(e.safe);
  CHECK(e.retained);
  CHECK(e.failed.empty());
}

TEST_CASE("one channel on one mesh is the single-channel supervisor, bit for bit", "[multichannel]") {
  Options o;
  const double fs = 10000.0;
  const std::size_t n = 20001;
  const double h = 4.0;  // um per kN: G_yu = 1 / h
  Supervisor single(UpdateOperators(o, n, fs, 1.0 / h));
  MultiSupervisor multi(MultiOperators(o, {{o.u_min_kN, o.u_max_kN, o.du_max_kN}}, {0}, {{h}}, Coordination::kParallel,
                                       0.0, n, fs));
  auto record = [&](int j) {
    std::vector<double> y(n);
    for (std::size_t k = 0; k < n; ++k)
      y[k] = 5.0 * std::sin(2.0 * 3.141592653589793 * 417.0 * static_cast<double>(k) / fs + 0.3 * j) / (1.0 + j);
    return y;
  };
  single.Start(record(0), {2.0, 10, 3.0});
  multi.Start({record(0)}, {{2.0, 10, 3.0}});
  const TrialMeasures measures[] = {{1.9, 9, 2.9}, {2.4, 9, 2.9}, {1.8, 9, 2.8}, {1.7, 14, 2.7}, {1.6, 8, 2.6}};
  for (int j = 1; j <= 5; ++j) {
    const std::vector<double> u = single.Propose();
    const Signals v = multi.Propose();
    REQUIRE(v.size() == 1);
    CHECK(u == v[0]);
    const Decision a = single.Report(record(j), measures[j - 1]);
    const MultiDecision b = multi.Report({record(j)}, {measures[j - 1]});
    CHECK(a.retained == b.retained);
    CHECK(a.gamma_next == b.gamma_next);
    CHECK(a.failed.size() == b.failed.size());
  }
  CHECK(single.retained_input() == multi.retained_inputs()[0]);
}
