// Multi-channel learning on a drivetrain against what does not come from the learner: the
// actuator-to-mesh gain matrix of the linear drivetrain against a finite-difference
// identification on the nonlinear model, the encoder DTE against the model's DTE, and the
// joint acceptance and the bounds read back from a run of the two-stage example.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "gearilc/experiments/multichannel.hpp"
#include "gearilc/experiments/trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {
// the two-stage learning example with every actuator as a channel; smooth: no TE, no TVMS
Config Smooth(double f_Hz) {
  std::vector<std::string> sets = {
      "learning.trials=0",
      "learning.channels=[{actuator: loa1}, {actuator: loa2}, {actuator: motor, feedback_mesh: stage1}, "
      "{actuator: aux2, feedback_mesh: stage2}]",
      "learning.gain_frequency_Hz=" + std::to_string(f_Hz)};
  for (int m = 0; m < 2; ++m) {
    sets.push_back("drivetrain.meshes[" + std::to_string(m) + "].transmission_error.amplitude_um=0");
    sets.push_back("drivetrain.meshes[" + std::to_string(m) + "].stiffness.harmonics=[]");
  }
  return LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"), sets);
}
}  // namespace

TEST_CASE("the actuator-to-mesh gain matrix against a finite-difference identification", "[multichannel]") {
  // 0 Hz: the static gains (the motor's torque goes into the speed loop: none on the meshes);
  // 150 Hz: between the speed loop and the first torsional mode, where every actuator moves
  // both meshes. The identification runs the nonlinear model in contact, with its speed
  // profile, so it differs from the linear model by the transients at the window's ramps, the
  // sweep of the speed and the load's speed term: statically by 1e-4 of each column's largest
  // entry (measured: 3.1e-5), at 150 Hz by at most 3.1 % of it (measured; checked at 4 %).
  const Config c = Smooth(150.0);  // valid at 150 Hz (the motor moves no mesh statically); H is taken at both
  for (double f : {0.0, 150.0}) {
    const Drivetrain plant(DrivetrainOf(c), c.task);
    const auto channels = ResolveChannels(c);
    const learner::Matrix H = GainMatrix(plant, channels, f);
    const learner::Matrix fd = IdentifyGains(c, {0.05, 0.05, 1.0, 1.0}, f);
    for (std::size_t ch = 0; ch < channels.size(); ++ch) {
      double scale = 0.0;
      for (std::size_t m = 0; m < 2; ++m) scale = std::max(scale, std::fabs(fd[m][ch]));
      INFO("f " << f << " Hz, channel " << channels[ch].actuator);
      for (std::size_t m = 0; m < 2; ++m) {
        INFO("mesh " << m << ": H " << H[m][ch] << ", finite differences " << fd[m][ch]);
        if (f == 0.0 && channels[ch].actuator == "motor") {
          CHECK(std::fabs(H[m][ch]) < 1e-9);
          CHECK(std::fabs(fd[m][ch]) < 0.01);  // um per N m: against about 1 um per N m at 150 Hz
        } else {
          CHECK(std::fabs(H[m][ch] - fd[m][ch]) <= (f == 0.0 ? 1e-4 : 0.04) * scale);
        }
      }
    }
    // the static line-of-action gain on its own mesh is 1 / k_m (the paper's G_yu)
    if (f == 0.0) {
      CHECK(H[0][0] == Approx(1e9 / 2.5e8).epsilon(1e-9));
      CHECK(H[1][1] == Approx(1e9 / 4.0e8).epsilon(1e-9));
    }
  }
}

TEST_CASE("the encoder DTE is the model's DTE at high resolution, within a count at 4096", "[multichannel]") {
  Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"), {"learning.trials=0"});
  const Drivetrain plant(DrivetrainOf(c), c.task);
  const TrialOutcome t = RunTrial(c, "baseline", false);
  for (int m = 0; m < 2; ++m) {
    c.measurement.dte = DteSource::kTrue;
    const std::vector<double> y = MeshFeedback(c, plant, t.result.trace, m, 0);
    c.measurement.dte = DteSource::kEncoders;
    const double r_p = plant.mesh(m).derived().base_radius_pinion_m, r_g = plant.mesh(m).derived().base_radius_gear_m;
    for (long counts : {4294967296L, 4096L}) {
      c.measurement.encoders.counts_per_rev = counts;
      const std::vector<double> e = MeshFeedback(c, plant, t.result.trace, m, 0);
      const double bound = 1e6 * (r_p + r_g) * 2.0 * 3.141592653589793 / static_cast<double>(counts);  // one count each
      double worst = 0.0;
      for (std::size_t k = 0; k < y.size(); ++k) worst = std::max(worst, std::fabs(e[k] - y[k]));
      INFO("mesh " << m << ", " << counts << " counts: worst " << worst << " um, bound " << bound << " um");
      CHECK(worst <= bound + 1e-6);
      if (counts == 4096) CHECK(worst > 0.25 * bound);  // the count is really there
      else CHECK(worst < 1e-3);
    }
  }
}

TEST_CASE("the deflection a force measurement gives follows the mesh force where the DTE is the TE", "[multichannel]") {
  // the planetary example's meshes comply with their 5 um TE: the DTE's AC RMS is near the
  // TE's, k_m times it 18 times the force's at 600 rpm; the deflection net of the TE, x - e,
  // is what k_m turns into the force's ripple (to the TVMS and damping terms: within 15 %)
  Config c = LoadConfig(testing::SourcePath("configs/examples/planetary.yaml"),
                        {"task.profile=constant", "task.speed_rpm=600", "task.horizon_s=0.5", "learning.trials=0",
                         "windows.mid_start_s=0.2", "windows.mid_end_s=0.5", "windows.steady_start_s=0.2"});
  const Drivetrain plant(DrivetrainOf(c), c.task);
  const TrialOutcome t = RunTrial(c, "baseline", false);
  auto ac_rms = [](const std::vector<double>& v, std::size_t a) {
    double mean = 0.0, s = 0.0;
    for (std::size_t k = a; k < v.size(); ++k) mean += v[k];
    mean /= static_cast<double>(v.size() - a);
    for (std::size_t k = a; k < v.size(); ++k) s += (v[k] - mean) * (v[k] - mean);
    return std::sqrt(s / static_cast<double>(v.size() - a));
  };
  for (int m : {0, 1, 6}) {
    const auto& mt = t.result.trace.meshes[static_cast<std::size_t>(m)];
    c.measurement.dte = DteSource::kTrue;
    const std::vector<double> x = MeshFeedback(c, plant, t.result.trace, m, 0);
    c.measurement.dte = DteSource::kDeflection;
    const std::vector<double> d = MeshFeedback(c, plant, t.result.trace, m, 0);
    for (std::size_t k = 0; k < d.size(); k += 97) CHECK(d[k] == Approx(x[k] - 1e6 * mt.e_m[k]).margin(1e-9));
    const double k_m = 5e8, force = ac_rms(mt.F_mesh_N, 2000);
    INFO(mt.name << ": force AC RMS " << force << " N, k_m x AC RMS " << k_m * 1e-6 * ac_rms(x, 2000)
                 << " N, k_m (x - e) AC RMS " << k_m * 1e-6 * ac_rms(d, 2000) << " N");
    CHECK(k_m * 1e-6 * ac_rms(x, 2000) > 10.0 * force);  // 18 times at 600 rpm
    CHECK(k_m * 1e-6 * ac_rms(d, 2000) == Approx(force).epsilon(0.15));
  }
}

TEST_CASE("two parallel channels on the two-stage example: no retained trial breaks a mesh, inputs in bounds",
          "[multichannel]") {
  for (const char* coordination : {"parallel", "joint"}) {
    const Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"),
                                {"learning.trials=6", std::string("learning.coordination=") + coordination});
    const LearningRun run = RunLearning(c);
    INFO(coordination);
    REQUIRE(run.channels.size() == 2);
    REQUIRE(run.mesh_names == std::vector<std::string>{"stage1", "stage2"});
    const auto& o = c.learning;
    int last = 0;  // the last retained trial (the baseline to begin with)
    for (const auto& t : run.trials) {
      for (std::size_t ch = 0; ch < 2; ++ch) {
        const auto& u = run.channels[ch].u_exec[static_cast<std::size_t>(t.trial)];
        const auto& b = run.channels[ch].bounds;
        CHECK(*std::max_element(u.begin(), u.end()) <= b.u_max + 1e-12);
        CHECK(*std::min_element(u.begin(), u.end()) >= b.u_min - 1e-12);
        for (std::size_t k = 1; k < u.size(); ++k) CHECK(std::fabs(u[k] - u[k - 1]) <= b.du_max + 1e-12);
      }
      if (!t.decision.retained) continue;
      for (std::size_t m = 0; m < 2; ++m) {
        const TrialMetrics& now = t.metrics.meshes[m].metrics;
        const TrialMetrics& ref = run.MetricsOf(last).meshes[m].metrics;
        CHECK(now.contact_loss_pct <= ref.contact_loss_pct + o.accept_loss_pp);
        CHECK(now.reengagements <= ref.reengagements + o.accept_reengagements);
        CHECK(now.mesh_force_peak_kN <= o.accept_peak_ratio * ref.mesh_force_peak_kN);
      }
      last = t.trial;
    }
    // the joint scores are the means over the meshes of each mesh's improvement against its own
    // baseline, I = 100 (M_0 - M_j) / max(|M_0|, eps), computed here from the metrics alone
    for (const auto& t : run.trials) {
      double dte = 0.0, force = 0.0;
      for (std::size_t m = 0; m < 2; ++m) {
        const TrialMetrics& b0 = run.baseline.metrics.meshes[m].metrics;
        const TrialMetrics& bj = t.metrics.meshes[m].metrics;
        dte += 0.5 * 100.0 * (b0.dte_ac_rms_um - bj.dte_ac_rms_um) / std::max(std::fabs(b0.dte_ac_rms_um), o.epsilon);
        force += 0.5 * 100.0 * (b0.mesh_force_ac_rms_kN - bj.mesh_force_ac_rms_kN) /
                 std::max(std::fabs(b0.mesh_force_ac_rms_kN), o.epsilon);
      }
      CHECK(t.scores.I_dte_rms == Approx(dte).epsilon(1e-12));
      CHECK(t.scores.I_force_rms == Approx(force).epsilon(1e-12));
    }
    // both meshes' mesh-force AC RMS fall at the trade-off pick
    const int pick = run.selection.tradeoff;
    REQUIRE(pick > 0);
    for (std::size_t m = 0; m < 2; ++m)
      CHECK(run.MetricsOf(pick).meshes[m].metrics.mesh_force_ac_rms_kN <
            run.baseline.metrics.meshes[m].metrics.mesh_force_ac_rms_kN);
  }
}
