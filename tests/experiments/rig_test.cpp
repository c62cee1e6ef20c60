// The rig learner against gearsim's own learning run: fed the plant's own records (the DTE
// as trace.h5 holds it, the mesh force, the contact measures), a session makes the run's
// decisions and proposes the run's inputs bit for bit, for the pair and for a two-stage
// drivetrain's two channels (the loop closed through the plant); a record's DTE and force figures are
// the plant's, its contact from the force close to the plant's contact state, and the
// estimates from the DTE alone near the plant's and on the safe side; bad records are
// refused with the sample named.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "gearilc/experiments/multichannel.hpp"
#include "gearilc/experiments/rig.hpp"
#include "gearilc/io/config.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

RigRecord RecordOf(const Trace& tr, bool force) {
  RigRecord r;
  r.meshes.resize(1);
  for (std::size_t k = 0; k < tr.size(); ++k) {
    r.meshes[0].dte_um.push_back(tr.x_rel_m[k] * 1e6);  // trace.h5's dte_um
    if (force) r.meshes[0].force_kN.push_back(tr.F_mesh_N[k] * 1e-3);
  }
  return r;
}

// every mesh's record of a drivetrain's trial (its mesh traces)
RigRecord MeshRecordsOf(const Trace& tr, bool force) {
  RigRecord r;
  for (const auto& mt : tr.meshes) {
    RigMeshRecord m;
    for (std::size_t k = 0; k < tr.size(); ++k) {
      m.dte_um.push_back(mt.x_rel_m[k] * 1e6);
      if (force) m.force_kN.push_back(mt.F_mesh_N[k] * 1e-3);
    }
    r.meshes.push_back(std::move(m));
  }
  return r;
}

RigMeasures MeasuresFrom(const TrialMetrics& m) { return {m.contact_loss_pct, m.reengagements, m.mesh_force_peak_kN}; }
std::vector<RigMeasures> MeshMeasuresFrom(const TrialMetrics& m) {
  std::vector<RigMeasures> out;
  for (const auto& mm : m.meshes) out.push_back(MeasuresFrom(mm.metrics));
  return out;
}

}  // namespace

TEST_CASE("fed the plant's own records, the rig makes gearsim run's decisions and inputs bit for bit", "[rig]") {
  LearningProblem p = testing::Nominal();
  p.learning.trials = 4;
  const LearningRun run = RunLearning(p);
  RigSession s(p);
  REQUIRE(s.samples() == run.u_exec_kN[0].size());
  for (int j = 0; j <= 4; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    REQUIRE(s.NextInputs().size() == 1);
    REQUIRE(s.NextInputs()[0] == run.u_exec_kN[ju]);
    const TrialResult r = j == 0 ? run.results[0] : SimulateRecord(p, run.u_exec_kN[ju]);
    const RigTrial& t = s.Report(RecordOf(r.trace, true), {MeasuresFrom(run.MetricsOf(j))});
    CHECK(t.trial == j);
    if (j > 0) {
      CHECK(t.decision.retained == run.trials[ju - 1].decision.retained);
      CHECK(t.decision.gamma_used == run.trials[ju - 1].decision.gamma_used);
    }
    // the window figures of a record that carries the force are the plant's
    CHECK(t.metrics.dte_ac_rms_um == Approx(run.MetricsOf(j).dte_ac_rms_um).epsilon(1e-12));
    CHECK(t.metrics.mesh_force_ac_rms_kN == Approx(run.MetricsOf(j).mesh_force_ac_rms_kN).epsilon(1e-12));
    // and the force estimated from the DTE and the input the trial ran is near the plant's
    const TrialMetrics est = s.MetricsOf(RecordOf(r.trace, false), {}, {run.u_exec_kN[ju]});
    CHECK(est.mesh_force_ac_rms_kN == Approx(run.MetricsOf(j).mesh_force_ac_rms_kN).epsilon(0.03));
  }
  CHECK(s.Select(s.Scores()).tradeoff == run.selection.tradeoff);
}

TEST_CASE("contact from a measured force is the plant's; the estimate from the DTE alone errs safe", "[rig]") {
  const LearningProblem p = testing::Nominal();
  const TrialOutcome base = RunTrial(p, "baseline", false);
  RigSession s(p);
  const learner::Signals zero(1, std::vector<double>(s.samples(), 0.0));
  const TrialMetrics with_force = s.MetricsOf(RecordOf(base.result.trace, true), {}, zero);
  // contact where the force is positive; the plant counts by its contact state, which holds
  // a few samples of zero force after a tensile release (3.35 % against 3.10 %, 31 against 30)
  CHECK(with_force.contact_loss_pct >= base.metrics.contact_loss_pct);
  CHECK(with_force.contact_loss_pct <= base.metrics.contact_loss_pct + 0.5);
  CHECK(std::labs(with_force.reengagements - base.metrics.reengagements) <= 2);
  CHECK(with_force.mesh_force_peak_kN == Approx(base.metrics.mesh_force_peak_kN).epsilon(1e-12));
  const TrialMetrics est = s.MetricsOf(RecordOf(base.result.trace, false), {}, zero);
  // the force from the relative motion's balance: within 2 % of the plant's AC RMS
  CHECK(est.mesh_force_ac_rms_kN == Approx(base.metrics.mesh_force_ac_rms_kN).epsilon(0.02));
  CHECK(est.contact_loss_pct >= base.metrics.contact_loss_pct);
  CHECK(est.contact_loss_pct <= base.metrics.contact_loss_pct + 2.0);
}

TEST_CASE("a rig session refuses what it cannot learn from", "[rig]") {
  const LearningProblem p = testing::Nominal();
  RigSession s(p);
  RigRecord short_record;
  short_record.meshes.resize(1);
  short_record.meshes[0].dte_um.assign(10, 1.0);
  CHECK_THROWS_WITH(s.Report(short_record, {}), Catch::Contains("has 10 samples"));
  RigRecord bad;
  bad.meshes.resize(1);
  bad.meshes[0].dte_um.assign(s.samples(), 100.0);
  bad.meshes[0].dte_um[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(s.Report(bad, {}), Catch::Contains("dte_um[7]"));
  CHECK(s.next_trial() == 0);  // nothing was reported
  // a drivetrain's record needs every mesh, and the measures every mesh's
  const Config two = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"));
  RigSession t(two);
  CHECK(t.meshes() == std::vector<std::string>{"stage1", "stage2"});
  CHECK(t.input_columns() == std::vector<std::string>{"loa1.u_kN", "loa2.u_kN", "motor.T_N_m", "aux2.T_N_m"});
  RigRecord one_mesh;
  one_mesh.meshes.resize(1);
  one_mesh.meshes[0].dte_um.assign(t.samples(), 100.0);
  CHECK_THROWS_WITH(t.Report(one_mesh, {}), Catch::Contains("1 meshes, the config 2"));
  RigRecord nan_second = one_mesh;
  nan_second.meshes.push_back(one_mesh.meshes[0]);
  nan_second.meshes[1].dte_um[3] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(t.Report(nan_second, {}), Catch::Contains("stage2.dte_um[3]"));
  CHECK_THROWS_WITH(t.Report(one_mesh, {RigMeasures{}}), Catch::Contains("meshes"));
  CHECK(t.next_trial() == 0);
  // a simulated sensor is not the rig's
  Config enc = two;
  enc.measurement.dte = DteSource::kEncoders;
  CHECK_THROWS_WITH(RigSession(enc), Catch::Contains("measurement.dte"));
}

TEST_CASE("on a two-stage drivetrain, two channels: the rig makes gearsim run's decisions and inputs to 1e-12",
          "[rig]") {
  // parallel and joint coordination, and the channels listed against the actuators' order:
  // the loop closed through the plant, each trial run with the rig's own proposal (its
  // columns back to the channels), each mesh's record and measures from that trial
  for (int variant = 0; variant < 3; ++variant) {
    LearningProblem p = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"));
    p.learning.trials = 4;
    p.channels.coordination = variant == 1 ? learner::Coordination::kJoint : learner::Coordination::kParallel;
    if (variant == 2) std::swap(p.channels.channels[0], p.channels.channels[1]);  // loa2 first
    const LearningRun run = RunLearning(p);
    RigSession s(p);
    REQUIRE(run.channels.size() == 2);
    const auto channels = ResolveChannels(p);
    const Drivetrain plant(DrivetrainOf(p), p.task);
    for (int j = 0; j <= 4; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      // the channels' actuators' columns (loa1, loa2 in the actuators' order) move; motor and aux2 stay 0
      REQUIRE(s.NextInputs().size() == 4);
      learner::Signals u;
      for (const auto& c : channels) u.push_back(s.NextInputs()[static_cast<std::size_t>(c.input)]);
      // to 1e-12 kN: the run's feedback is (x_rel - bias) 1e6, the rig's dte_um - 1e6 bias
      for (std::size_t c = 0; c < 2; ++c) {
        REQUIRE(u[c].size() == run.channels[c].u_exec[ju].size());
        double worst = 0.0;
        for (std::size_t k = 0; k < s.samples(); ++k) worst = std::max(worst, std::fabs(u[c][k] - run.channels[c].u_exec[ju][k]));
        CHECK(worst <= 1e-12);
        if (j == 4) CHECK(learner::MaxAbs(u[c]) > 0.05);  // the channels learned
      }
      CHECK(learner::MaxAbs(s.NextInputs()[2]) == 0.0);
      CHECK(learner::MaxAbs(s.NextInputs()[3]) == 0.0);
      const TrialResult r = SimulateChannels(p, plant, channels, u, p.numerics);
      const RigTrial& t = s.Report(MeshRecordsOf(r.trace, true), MeshMeasuresFrom(run.MetricsOf(j)));
      if (j > 0) {
        const auto& d = run.trials[ju - 1].decision;
        CHECK(t.decision.retained == d.retained);
        CHECK(t.decision.gamma_used == d.gamma_used);
        CHECK(t.decision.failed == d.failed);
      }
      REQUIRE(t.metrics.meshes.size() == 2);
      for (std::size_t m = 0; m < 2; ++m)
        CHECK(t.metrics.meshes[m].metrics.dte_ac_rms_um ==
              Approx(run.MetricsOf(j).meshes[m].metrics.dte_ac_rms_um).epsilon(1e-12));
    }
    const auto scores = s.Scores();
    for (std::size_t j = 0; j < scores.size(); ++j) {
      CHECK(scores[j].I_force_rms == Approx(run.trials[j].scores.I_force_rms).epsilon(1e-12));
      CHECK(scores[j].C_u == Approx(run.trials[j].scores.C_u).epsilon(1e-12));
    }
    const learner::Selection sel = s.Select(scores);
    CHECK(sel.tradeoff == run.selection.tradeoff);
    CHECK(sel.performance == run.selection.performance);
  }
}

TEST_CASE("a drivetrain mesh's force estimated by its contact law is the plant's", "[rig]") {
  // the law at the recorded DTE, its rate a central difference, the task's mesh phase: against
  // the plant's own force and contact state on both stages of the baseline
  const LearningProblem p = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"));
  const TrialOutcome base = RunTrial(p, "baseline", false);
  RigSession s(p);
  const learner::Signals zero(4, std::vector<double>(s.samples(), 0.0));
  const TrialMetrics est = s.MetricsOf(MeshRecordsOf(base.result.trace, false), {}, zero);
  for (std::size_t m = 0; m < 2; ++m) {
    const TrialMetrics& e = est.meshes[m].metrics;
    const TrialMetrics& b = base.metrics.meshes[m].metrics;
    CHECK(e.mesh_force_ac_rms_kN == Approx(b.mesh_force_ac_rms_kN).epsilon(0.01));
    CHECK(e.mesh_force_peak_kN == Approx(b.mesh_force_peak_kN).epsilon(0.02));
    CHECK(std::fabs(e.contact_loss_pct - b.contact_loss_pct) <= 0.2);
    CHECK(std::labs(e.reengagements - b.reengagements) <= 1);
  }
}
