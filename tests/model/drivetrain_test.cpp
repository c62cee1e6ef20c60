// The drivetrain model against what does not come from it: the paper's pair (its other
// spelling, bit for bit), eigen-solutions of M and K written here from the equations of
// motion, the statics of a reducer driven at its motor, the drive's kinematics, each mesh's
// contact changes on the grid bracketed by that mesh's located events, and RK4 against CVODE.

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>

#include "gearilc/experiments/learning.hpp"
#include "gearilc/experiments/modes.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/model/drivetrain.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {
constexpr double kPi = 3.141592653589793;

Config Example(const std::string& name, const std::vector<std::string>& sets = {}) {
  return LoadConfig(testing::SourcePath("configs/examples/" + name + ".yaml"), sets);
}

double BaseRadius(double module_mm, int teeth) { return module_mm * 1e-3 * teeth / 2.0 * std::cos(20.0 * kPi / 180.0); }

// the natural frequencies of K phi = w^2 M phi, ascending, in Hz (0 for the rigid mode)
std::vector<double> Frequencies(const Eigen::MatrixXd& K, const Eigen::VectorXd& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, Eigen::MatrixXd(m.asDiagonal()));
  std::vector<double> f;
  for (Eigen::Index i = 0; i < m.size(); ++i) f.push_back(std::sqrt(std::max(0.0, eig.eigenvalues()(i))) / (2 * kPi));
  return f;
}

std::vector<double> ModelFrequencies(const Config& c) {
  std::vector<double> f;
  for (const auto& m : RunModes(c).modes) f.push_back(m.frequency_Hz);
  return f;
}
}  // namespace

TEST_CASE("the paper's pair spelled as a drivetrain is the paper's pair, bit for bit", "[drivetrain]") {
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{}, {"learning.trials=2"}, {"task.profile=constant", "task.speed_rpm=600", "task.horizon_s=1.2", "learning.trials=0"}}) {
    std::vector<std::string> d_sets = sets;
    Config paper = LoadConfig(testing::SourcePath("configs/nominal.yaml"), sets);
    Config dt = Example("drivetrain_nominal", d_sets);
    paper.learning.trials = std::min(paper.learning.trials, 2);
    dt.learning.trials = paper.learning.trials;
    const LearningRun a = RunLearning(paper), b = RunLearning(dt);
    REQUIRE(a.trials.size() == b.trials.size());
    CHECK(MetricValues(a.baseline.metrics) == MetricValues(b.baseline.metrics));
    CHECK(a.baseline.result.trace.x_rel_m == b.baseline.result.trace.x_rel_m);
    CHECK(a.baseline.result.trace.F_mesh_N == b.baseline.result.trace.F_mesh_N);
    CHECK(a.baseline.result.events.size() == b.baseline.result.events.size());
    for (std::size_t j = 0; j < a.trials.size(); ++j) {
      CHECK(MetricValues(a.trials[j].metrics) == MetricValues(b.trials[j].metrics));
      CHECK(a.trials[j].decision.retained == b.trials[j].decision.retained);
    }
    // the drivetrain spelling also reports its one mesh, equal to the flat figures
    REQUIRE(b.baseline.metrics.meshes.size() == 1);
    CHECK(MetricValues(b.baseline.metrics.meshes[0].metrics) == MetricValues(b.baseline.metrics));
  }
}

TEST_CASE("two-stage natural frequencies equal the eigen-solution of its equations", "[drivetrain]") {
  // q = [motor, p1, g1, p2, g2]; U = k1 (m - p1)^2 / 2 + k_a (r1 p1 - R1 g1)^2 / 2 + k2 (g1 - p2)^2 / 2
  //   + k_b (r2 p2 - R2 g2)^2 / 2, every angle in the sense the motor turns it
  const double r1 = BaseRadius(3, 25), R1 = BaseRadius(3, 50), r2 = BaseRadius(4, 20), R2 = BaseRadius(4, 60);
  const double k1 = 2e5, k2 = 5e5, ka = 2.5e8, kb = 4e8;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(5, 5);
  auto spring = [&](double k, Eigen::VectorXd d) { K += k * d * d.transpose(); };
  Eigen::VectorXd d(5);
  d << 1, -1, 0, 0, 0;
  spring(k1, d);
  d << 0, r1, -R1, 0, 0;
  spring(ka, d);
  d << 0, 0, 1, -1, 0;
  spring(k2, d);
  d << 0, 0, 0, r2, -R2;
  spring(kb, d);
  Eigen::VectorXd m(5);
  m << 0.05, 0.0280625, 0.11225, 0.03, 0.6;
  const auto expected = Frequencies(K, m);
  const auto got = ModelFrequencies(Example("two_stage"));
  REQUIRE(got.size() == 5);
  CHECK(got[0] == 0.0);
  for (std::size_t i = 1; i < 5; ++i) CHECK(got[i] == Approx(expected[i]).epsilon(1e-9));
}

TEST_CASE("lateral-torsional natural frequencies equal the eigen-solution of Kahraman's model", "[drivetrain]") {
  // q = [theta_p, x_p, y_p, theta_g, x_g, y_g]; the line of action along y:
  // delta = r_p theta_p - r_g theta_g + y_p - y_g; bearings k_b in x and y
  const double rp = BaseRadius(3, 25), rg = BaseRadius(3, 50), km = 2.5e8, kbr = 1e9;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(6, 6);
  Eigen::VectorXd d(6);
  d << rp, 0, 1, -rg, 0, -1;
  K += km * d * d.transpose();
  for (int i : {1, 2, 4, 5}) K(i, i) += kbr;
  Eigen::VectorXd m(6);
  m << 0.0280625, 5, 5, 0.11225, 10, 10;
  const auto expected = Frequencies(K, m);
  const auto got = ModelFrequencies(Example("lateral_torsional"));
  REQUIRE(got.size() == 6);
  for (std::size_t i = 1; i < 6; ++i) CHECK(got[i] == Approx(expected[i]).epsilon(1e-9));
  // the x translations are off the line of action: sqrt(k_b / m) alone
  CHECK(std::count_if(got.begin(), got.end(), [&](double f) {
          return std::fabs(f - std::sqrt(kbr / 10.0) / (2 * kPi)) < 1e-6;
        }) == 1);
}

TEST_CASE("a reducer driven at its motor carries its load through both meshes (statics)", "[drivetrain]") {
  // at rest under T at g2: stage 2 carries T / R2, stage 1 (T r2 / R2) / R1, the shafts T r2 / R2
  // and T r2 r1 / (R2 R1); the drive body holds the task's angle exactly
  Config c = Example("two_stage", {"drivetrain.loads[0].speed_linear_N_m_s_per_rad=0", "task.horizon_s=0.05", "task.accel_end_s=0.02", "task.brake_end_s=0.04",
                                   "learning.trials=0", "windows.mid_start_s=0", "windows.mid_end_s=0.05",
                                   "windows.steady_start_s=0"});
  const double r1 = BaseRadius(3, 25), R1 = BaseRadius(3, 50), r2 = BaseRadius(4, 20), R2 = BaseRadius(4, 60);
  const double T = 450.0;
  const TrialOutcome o = RunTrial(c, "t", false);
  const Trace& tr = o.result.trace;
  REQUIRE(tr.meshes.size() == 2);
  // the equilibrium is at k_m; the force at t = 0 is at the TVMS's k_t there
  auto static_force = [&](std::size_t m) { return tr.meshes[m].F_mesh_N[0] * c.drivetrain.meshes[m].params.mesh_stiffness_N_per_m / tr.meshes[m].k_t_N_per_m[0]; };
  CHECK(static_force(1) == Approx(T / R2).epsilon(1e-9));
  CHECK(static_force(0) == Approx(T * r2 / R2 / R1).epsilon(1e-9));
  CHECK(tr.shafts[1].torque_N_m[0] == Approx(T * r2 / R2).epsilon(1e-9));
  CHECK(tr.shafts[0].torque_N_m[0] == Approx(T * r2 / R2 * r1 / R1).epsilon(1e-9));
  for (std::size_t k = 0; k < tr.size(); k += 37)
    CHECK(tr.bodies[0].theta_rad[k] == Approx(c.task.AngleAt(tr.t_s[k])).margin(1e-12));
  // the mean drive instead spreads the drive torque by inertia: stage 2 carries less than T / R2
  c.drivetrain.drive = DrivetrainParams::Drive::kMean;
  const TrialOutcome mean = RunTrial(c, "t", false);
  CHECK(mean.result.trace.meshes[1].F_mesh_N[0] * 4e8 / mean.result.trace.meshes[1].k_t_N_per_m[0] < 0.9 * T / R2);
}

TEST_CASE("every mesh's contact changes on the grid are bracketed by that mesh's located events", "[drivetrain]") {
  const Config c = Example("two_stage", {"task.horizon_s=0.7", "task.brake_end_s=0.6", "learning.trials=0", "windows.steady_start_s=0.65",
                                         "learning.window_end_s=0.7", "learning.window_start_s=0.1"});
  const TrialOutcome o = RunTrial(c, "t", false);
  const Trace& tr = o.result.trace;
  int changes = 0;
  for (int m = 0; m < 2; ++m) {
    int own = 0;
    for (const Event& e : o.result.events) own += e.mesh == m && e.kind != EventKind::kStageSwitch;
    CHECK(own > 10);
    const auto& ic = tr.meshes[static_cast<std::size_t>(m)].I_c;
    for (std::size_t k = 1; k < ic.size(); ++k) {
      if (ic[k] == ic[k - 1]) continue;
      ++changes;
      bool bracketed = false;
      for (const Event& e : o.result.events)
        bracketed = bracketed || (e.mesh == m && (e.kind == EventKind::kContactLoss || e.kind == EventKind::kReengagement ||
                                                  e.kind == EventKind::kFlankSwitch) &&
                                  e.t_s > tr.t_s[k - 1] && e.t_s <= tr.t_s[k] + 1e-12);
      INFO("mesh " << m << " sample " << k);
      CHECK(bracketed);
    }
  }
  CHECK(changes > 20);
}

TEST_CASE("RK4 agrees with CVODE on the nonlinear two-stage trial", "[drivetrain]") {
  const std::vector<std::string> sets{"task.horizon_s=0.6", "task.accel_end_s=0.3", "task.brake_end_s=0.5", "learning.trials=0", "windows.mid_start_s=0.4",
                                      "windows.mid_end_s=0.6", "windows.steady_start_s=0.5",
                                      "learning.window_end_s=0.6", "learning.window_start_s=0.1"};
  const Config cv = Example("two_stage", sets);
  std::vector<std::string> rk = sets;
  rk.push_back("numerics.integrator=rk4");
  const TrialOutcome a = RunTrial(cv, "cvode", false), b = RunTrial(Example("two_stage", rk), "rk4", false);
  for (std::size_t m = 0; m < 2; ++m) {
    const auto& x = a.metrics.meshes[m].metrics;
    const auto& y = b.metrics.meshes[m].metrics;
    INFO("mesh " << m);
    CHECK(y.dte_ac_rms_um == Approx(x.dte_ac_rms_um).epsilon(1e-5));
    CHECK(y.mesh_force_ac_rms_kN == Approx(x.mesh_force_ac_rms_kN).epsilon(1e-5));
    CHECK(y.contact_loss_pct == x.contact_loss_pct);
    CHECK(y.events == x.events);
  }
}

TEST_CASE("a motor-driven reducer's meshes carry the torque that accelerates the bodies after them", "[drivetrain]") {
  // no load, no TVMS, no TE: on the run-up (a = omega_h / t_1) stage 2 carries, on average, the
  // torque J_g2 a / 6 that accelerates g2, over R2; the mean drive would spread it instead
  const std::vector<std::string> sets{"drivetrain.loads[0].torque_N_m=0", "drivetrain.loads[0].speed_linear_N_m_s_per_rad=0",
                                      "terms.tvms=false", "terms.transmission_error=false", "task.horizon_s=0.6",
                                      "task.accel_end_s=0.5", "task.brake_end_s=0.55", "learning.trials=0",
                                      "windows.mid_start_s=0.2", "windows.mid_end_s=0.45", "windows.steady_start_s=0.45",
                                      "learning.window_start_s=0.1", "learning.window_end_s=0.6"};
  const Config c = Example("two_stage", sets);
  const double a = c.task.high_speed_rad_per_s / c.task.accel_end_s;
  const double R2 = BaseRadius(4, 60), r2 = BaseRadius(4, 20), R1 = BaseRadius(3, 50);
  const TrialOutcome o = RunTrial(c, "t", false);
  const Trace& tr = o.result.trace;
  double F2 = 0.0, F1 = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < tr.size(); ++k)
    if (tr.t_s[k] >= 0.2 && tr.t_s[k] <= 0.45) F2 += tr.meshes[1].F_mesh_N[k], F1 += tr.meshes[0].F_mesh_N[k], ++n;
  F2 /= n;
  F1 /= n;
  const double a_g2 = a * (25.0 / 50.0) * (20.0 / 60.0), a_p2 = a * 0.5;
  CHECK(F2 == Approx(0.6 * a_g2 / R2).epsilon(0.02));
  // stage 1 drives g1, p2 and, through stage 2, g2
  CHECK(F1 == Approx(((0.11225 + 0.03) * a_p2 + 0.6 * a_g2 / R2 * r2) / R1).epsilon(0.02));
}
