// The rig learner against gearsim's own learning run: fed the plant's own records (the DTE
// as trace.h5 holds it, the mesh force, the contact measures), a session makes the run's
// decisions and proposes the run's inputs bit for bit; a record's DTE and force figures are
// the plant's, its contact from the force close to the plant's contact state, and the
// estimates from the DTE alone near the plant's and on the safe side; bad records are
// refused with the sample named.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "gearilc/experiments/rig.hpp"
#include "gearilc/io/config.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

RigRecord RecordOf(const Trace& tr, bool force) {
  RigRecord r;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    r.dte_um.push_back(tr.x_rel_m[k] * 1e6);  // trace.h5's dte_um
    if (force) r.force_kN.push_back(tr.F_mesh_N[k] * 1e-3);
  }
  return r;
}

RigMeasures MeasuresFrom(const TrialMetrics& m) { return {m.contact_loss_pct, m.reengagements, m.mesh_force_peak_kN}; }

}  // namespace

TEST_CASE("fed the plant's own records, the rig makes gearsim run's decisions and inputs bit for bit", "[rig]") {
  LearningProblem p = testing::Nominal();
  p.learning.trials = 4;
  const LearningRun run = RunLearning(p);
  RigSession s(p);
  REQUIRE(s.samples() == run.u_exec_kN[0].size());
  for (int j = 0; j <= 4; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    REQUIRE(s.NextInput() == run.u_exec_kN[ju]);
    const TrialResult r = j == 0 ? run.baseline.result : SimulateRecord(p, run.u_exec_kN[ju]);
    const RigTrial& t = s.Report(RecordOf(r.trace, true), MeasuresFrom(run.MetricsOf(j)));
    CHECK(t.trial == j);
    if (j > 0) {
      CHECK(t.decision.retained == run.trials[ju - 1].decision.retained);
      CHECK(t.decision.gamma_used == run.trials[ju - 1].decision.gamma_used);
    }
    // the window figures of a record that carries the force are the plant's
    CHECK(t.metrics.dte_ac_rms_um == Approx(run.MetricsOf(j).dte_ac_rms_um).epsilon(1e-12));
    CHECK(t.metrics.mesh_force_ac_rms_kN == Approx(run.MetricsOf(j).mesh_force_ac_rms_kN).epsilon(1e-12));
    // and the force estimated from the DTE and the input the trial ran is near the plant's
    const TrialMetrics est = s.MetricsOf(RecordOf(r.trace, false), std::nullopt, run.u_exec_kN[ju]);
    CHECK(est.mesh_force_ac_rms_kN == Approx(run.MetricsOf(j).mesh_force_ac_rms_kN).epsilon(0.03));
  }
  CHECK(s.Select(s.Scores()).tradeoff == run.selection.tradeoff);
}

TEST_CASE("contact from a measured force is the plant's; the estimate from the DTE alone errs safe", "[rig]") {
  const LearningProblem p = testing::Nominal();
  const TrialOutcome base = RunTrial(p, "baseline", false);
  RigSession s(p);
  const std::vector<double> zero(s.samples(), 0.0);
  const TrialMetrics with_force = s.MetricsOf(RecordOf(base.result.trace, true), std::nullopt, zero);
  // contact where the force is positive; the plant counts by its contact state, which holds
  // a few samples of zero force after a tensile release (3.35 % against 3.10 %, 31 against 30)
  CHECK(with_force.contact_loss_pct >= base.metrics.contact_loss_pct);
  CHECK(with_force.contact_loss_pct <= base.metrics.contact_loss_pct + 0.5);
  CHECK(std::labs(with_force.reengagements - base.metrics.reengagements) <= 2);
  CHECK(with_force.mesh_force_peak_kN == Approx(base.metrics.mesh_force_peak_kN).epsilon(1e-12));
  const TrialMetrics est = s.MetricsOf(RecordOf(base.result.trace, false), std::nullopt, zero);
  // the force from the relative motion's balance: within 2 % of the plant's AC RMS
  CHECK(est.mesh_force_ac_rms_kN == Approx(base.metrics.mesh_force_ac_rms_kN).epsilon(0.02));
  CHECK(est.contact_loss_pct >= base.metrics.contact_loss_pct);
  CHECK(est.contact_loss_pct <= base.metrics.contact_loss_pct + 2.0);
}

TEST_CASE("a rig session refuses what it cannot learn from", "[rig]") {
  const LearningProblem p = testing::Nominal();
  RigSession s(p);
  RigRecord short_record;
  short_record.dte_um.assign(10, 1.0);
  CHECK_THROWS_WITH(s.Report(short_record, std::nullopt), Catch::Contains("has 10 samples"));
  RigRecord bad;
  bad.dte_um.assign(s.samples(), 100.0);
  bad.dte_um[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(s.Report(bad, std::nullopt), Catch::Contains("dte_um[7]"));
  CHECK(s.next_trial() == 0);  // nothing was reported
  const Config two = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"));
  CHECK_THROWS_WITH(RigSession(two), Catch::Contains("several channels"));
}
