// The nominal figures: regression against stored values, convergence as tolerances
// tighten, the RK4 cross-check, the invariants on the sampled trace, and the ablation.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("nominal baseline: regression values", "[experiment][regression]") {
  // Produced by `gearsim run configs/nominal.yaml` (CVODE Adams, rtol 1e-8) on 2026-12-12;
  // the independent implementation of docs/model.md gives 19.66 / 1.555 / 3.10 / 30.
  const auto t = RunTrial(testing::Nominal(), "baseline", false);
  CHECK(t.metrics.dte_ac_rms_um == Approx(19.6648).epsilon(1e-4));
  CHECK(t.metrics.mesh_force_ac_rms_kN == Approx(1.5554).epsilon(1e-4));
  CHECK(t.metrics.dte_p2p_um == Approx(66.627).epsilon(1e-4));
  CHECK(t.metrics.mesh_force_p2p_kN == Approx(6.3925).epsilon(1e-4));
  CHECK(t.metrics.contact_loss_pct == Approx(100.0 * 62 / 2001));
  CHECK(t.metrics.reengagements == 30);
  // acceptance against docs/model.md: 0.5 % on the RMS values
  CHECK(t.metrics.dte_ac_rms_um == Approx(19.66).epsilon(0.005));
  CHECK(t.metrics.mesh_force_ac_rms_kN == Approx(1.555).epsilon(0.005));
}

TEST_CASE("sampled trace invariants on the nominal baseline", "[experiment][invariants]") {
  const auto t = RunTrial(testing::Nominal(), "baseline", false);
  const auto& tr = t.result.trace;
  REQUIRE(tr.size() == 20001);
  CHECK(tr.x_rel_m[0] == Approx(160e-6).epsilon(1e-12));
  CHECK(tr.omega_avg_rad_per_s[5000] == Approx(104.72).margin(0.005));
  const Task task = testing::Nominal().task;
  long in_contact_clipped = 0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    REQUIRE(tr.F_n_N[k] >= 0.0);
    if (tr.I_c[k] == 0) {
      REQUIRE(tr.F_mesh_N[k] == 0.0);
      REQUIRE(std::fabs(tr.x_gap_m[k]) <= 150e-6 + 1e-12);
    } else {
      REQUIRE(std::fabs(tr.x_gap_m[k]) >= 150e-6 - 1e-12);
      if (tr.F_n_N[k] == 0.0) ++in_contact_clipped;
    }
    // the normal force from Eq. 11-14 recomputed from the sampled state: k_t delta + c delta',
    // clipped at 0, with delta' = s (v_rel - e') including the TE rate
    if (tr.I_c[k] == 1) {
      const GearParams& g = testing::Nominal().gear;
      const double s = tr.x_gap_m[k] > 0 ? 1.0 : -1.0;
      const double e_rate = g.te_amplitude_m * g.teeth_pinion * tr.omega_avg_rad_per_s[k] *
                            std::cos(g.teeth_pinion * tr.theta_avg_rad[k]);
      const double trial = tr.k_t_N_per_m[k] * (std::fabs(tr.x_gap_m[k]) - 150e-6) +
                           g.contact_damping_N_s_per_m * s * (tr.v_rel_m_per_s[k] - e_rate);
      REQUIRE(tr.F_n_N[k] == Approx(std::max(0.0, trial)).margin(1e-6));
      REQUIRE(tr.s_c[k] == static_cast<int>(s));
    }
    // the task is followed exactly: theta and omega are the closed-form profile
    REQUIRE(tr.omega_avg_rad_per_s[k] == Approx(task.SpeedAt(tr.t_s[k])).margin(1e-8));
  }
  CHECK(t.metrics.events[static_cast<int>(EventKind::kTensileRelease)] > 0);
}

TEST_CASE("convergence: window metrics change < 0.05 % when rtol tightens 10x", "[experiment][convergence]") {
  const auto t = RunTrial(testing::Nominal(), "baseline", true);
  REQUIRE(t.check);
  for (const auto& m : t.check->metrics) {
    INFO(m.name << ": " << m.value << " vs " << m.tight_value);
    CHECK(m.rel_change < 5e-4);
  }
  CHECK(t.check->all_converged);
}

TEST_CASE("CVODE and the RK4 cross-check agree within 0.2 % on the nominal baseline", "[experiment][crosscheck]") {
  Config c = testing::Nominal();
  const auto cv = RunTrial(c, "cvode", false);
  c.numerics.integrator = IntegratorKind::kRk4;
  const auto rk = RunTrial(c, "rk4", false);
  const auto a = MetricValues(cv.metrics), b = MetricValues(rk.metrics);
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO(a[i].first << ": cvode " << a[i].second << ", rk4 " << b[i].second);
    CHECK(RelativeChange(a[i].second, b[i].second) < 2e-3);
  }
  CHECK(cv.metrics.reengagements == rk.metrics.reengagements);
}


TEST_CASE("a solver failure in the --check repeat says so", "[experiment][check]") {
  Config c = testing::Nominal();
  c.check.tighten_factor = 1e12;  // rtol 1e-20: below what CVODE can deliver
  try {
    RunTrial(c, "baseline", true);
    FAIL("no error");
  } catch (const SolverFailure& e) {
    CHECK(std::string(e.what()).find("in the --check repeat (tolerances / 1e+12)") == 0);
    CHECK(std::string(e.what()).find("at t = ") != std::string::npos);
  }
}
