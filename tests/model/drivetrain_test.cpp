// The drivetrain model against what does not come from it: the paper's pair (its other
// spelling, bit for bit), eigen-solutions of M and K written here from the equations of
// motion, the statics of a reducer driven at its motor, the drive's kinematics, each mesh's
// contact changes on the grid bracketed by that mesh's located events, and RK4 against CVODE.

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <complex>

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

TEST_CASE("a body's torque actuator on the single-mesh drivetrain acts once: r_p T / I_p on the deflection",
          "[drivetrain]") {
  // the pair's equations: I_p theta_p'' = T - r_p F, so x_rel = r_p theta_p - r_g theta_g gains
  // r_p T / I_p; the wheel is made heavier so that r^2 / I differs between the two bodies and
  // neither twice that (the torque counted on two paths) nor T / (r_p m_eq) (a torque pair) passes
  const Config c = Example("drivetrain_nominal", {"drivetrain.bodies[1].inertia_kg_m2=0.2", "learning.trials=0",
                                                  "actuators=[{name: m, kind: torque, body: pinion}]"});
  const Drivetrain plant(DrivetrainOf(c), c.task);
  const StateVector x = plant.InitialState();
  const Modes modes = plant.ClassifyModes(x);
  HeldInput none, torque;
  torque.F_c_N = 10.0;  // N m: the first input is the actuator's
  std::vector<double> dx0(plant.size()), dx1(plant.size());
  plant.Rhs(0.0, x, modes, Piece{}, none, dx0);
  plant.Rhs(0.0, x, modes, Piece{}, torque, dx1);
  const double r_p = BaseRadius(3.0, 25);
  CHECK(dx1[1] - dx0[1] == Approx(r_p * 10.0 / 0.0280625).epsilon(1e-12));
  for (std::size_t i = 0; i < dx0.size(); ++i)
    if (i != 1) CHECK(dx1[i] == dx0[i]);  // the deflection's rate, the task's angle and speed
}

TEST_CASE("an impact meets m_eq under the mean drive, and the driven body held under a body drive", "[drivetrain]") {
  // the pair with both bodies free: m_eq = J_p J_g / (J_p r_g^2 + J_g r_p^2); driven at the
  // pinion by an ideal speed source, the pinion does not give way and an impact meets J_g / r_g^2
  // (the heavier wheel keeps the two apart from each other and from J_p / r_p^2)
  for (const bool body : {false, true}) {
    std::vector<std::string> sets = {"drivetrain.bodies[1].inertia_kg_m2=0.2", "learning.trials=0"};
    if (body) sets.push_back("drivetrain.drive.kind=body");
    const Config c = Example("drivetrain_nominal", sets);
    const Drivetrain plant(DrivetrainOf(c), c.task);
    StateVector x = plant.InitialState();
    x[1] += 0.01;  // the deflection's rate: an approach of about 1 cm/s
    const Impact i = plant.ImpactAt(x, 0, Flank::kPositive);
    const double v = i.approach_velocity_m_per_s;
    REQUIRE(std::fabs(v) > 1e-3);
    const double r_p = BaseRadius(3.0, 25), r_g = BaseRadius(3.0, 50), Jp = 0.0280625, Jg = 0.2;
    const double m = body ? Jg / (r_g * r_g) : Jp * Jg / (Jp * r_g * r_g + Jg * r_p * r_p);
    INFO((body ? "body drive" : "mean drive"));
    CHECK(i.impact_energy_J == Approx(0.5 * m * v * v).epsilon(1e-9));
  }
}

TEST_CASE("the single-mesh drivetrain starts on the paper's gap with its mesh phase shifted", "[drivetrain]") {
  // Eq. 16's start is a gap x_rel - e = x_bias = 160 um; phase_cycles = 0.25 moves the TE by a
  // quarter mesh cycle, e(0) = 20 sin(-pi / 2) um = -20 um, so x_rel(0) must follow it to 140 um
  for (const char* cycles : {"0", "0.25"}) {
    const Config c = Example("drivetrain_nominal", {std::string("drivetrain.meshes[0].phase_cycles=") + cycles,
                                                    "learning.trials=0"});
    const Drivetrain plant(DrivetrainOf(c), c.task);
    const StateVector x = plant.InitialState();
    INFO("phase_cycles " << cycles << ": x_rel(0) " << x[0] * 1e6 << " um");
    CHECK(x[0] == Approx(160e-6 + (std::string(cycles) == "0" ? 0.0 : -20e-6)).epsilon(1e-12));
    CHECK(x[1] == 0.0);  // at rest: no TE rate
  }
}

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
    REQUIRE(a.results[0].trace.size() == b.results[0].trace.size());
    REQUIRE(a.results[0].trace.size() > 0);
    CHECK(a.results[0].trace.x_rel_m == b.results[0].trace.x_rel_m);
    CHECK(a.results[0].trace.F_mesh_N == b.results[0].trace.F_mesh_N);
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
  // held at rest the train stays in that equilibrium: the load and the meshes balance in the
  // right-hand side as they do in the statics
  Config rest = c;
  rest.task.profile = SpeedProfile::kConstant;
  rest.task.speed_rad_per_s = 0.0;
  rest.terms.tvms = false;  // the equilibrium is at k_m
  const TrialOutcome still = RunTrial(rest, "rest", false);
  for (std::size_t m = 0; m < 2; ++m)
    CHECK(still.result.trace.meshes[m].F_mesh_N.back() == Approx(m == 1 ? T / R2 : T * r2 / R2 / R1).epsilon(1e-6));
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
    // each mesh's metrics count its own events alone (and the task's stage switches)
    long counted = 0, stages = 0;
    for (long n : o.metrics.meshes[static_cast<std::size_t>(m)].metrics.events) counted += n;
    for (const Event& e : o.result.events) stages += e.kind == EventKind::kStageSwitch;
    CHECK(counted == own + stages);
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

TEST_CASE("the linear two-stage response to TE at constant speed is its MDOF frequency response", "[drivetrain]") {
  // no backlash, a two-sided linear contact, no TVMS: a linear time-invariant train at 600 rpm,
  // each mesh excited by its TE e_m = e_a sin(Omega_m t); the motor holds its angle (body drive).
  // The steady deflection of mesh m at Omega_m is |D_m (K - Omega^2 M + i Omega C)^-1 D_m' (k_m + i Omega c_m)| e_a
  // over the four free bodies p1, g1, p2, g2, written here from the equations of motion
  const std::vector<std::string> sets{
      "task.profile=constant", "task.speed_rpm=600", "task.horizon_s=1.0", "learning.trials=0",
      "terms.tvms=false", "drivetrain.meshes[0].contact.law=linear", "drivetrain.meshes[1].contact.law=linear",
      "drivetrain.meshes[0].contact.half_backlash_um=0", "drivetrain.meshes[1].contact.half_backlash_um=0",
      "windows.mid_start_s=0.6", "windows.mid_end_s=1.0", "windows.steady_start_s=0.6"};
  const Config c = Example("two_stage", sets);
  const TrialOutcome o = RunTrial(c, "t", false);
  const Trace& tr = o.result.trace;
  const double w = 600.0 * 2 * kPi / 60.0;
  const double r1 = BaseRadius(3, 25), R1 = BaseRadius(3, 50), r2 = BaseRadius(4, 20), R2 = BaseRadius(4, 60);
  const double Om[2] = {25 * w, 20 * w * 0.5}, ea[2] = {20e-6, 15e-6}, km[2] = {2.5e8, 4e8}, cm[2] = {4783.0, 8000.0};
  Eigen::MatrixXd M = Eigen::Vector4d(0.0280625, 0.11225, 0.03, 0.6).asDiagonal();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(4, 4), C = Eigen::MatrixXd::Zero(4, 4);
  Eigen::Vector4d D[2];
  D[0] << r1, -R1, 0, 0;
  D[1] << 0, 0, r2, -R2;
  Eigen::Vector4d s2(0, 1, -1, 0);
  K(0, 0) += 2e5, C(0, 0) += 2.0;  // shaft s1 to the motor, whose angle is the task's
  K += 5e5 * s2 * s2.transpose(), C += 5.0 * s2 * s2.transpose();
  for (int m = 0; m < 2; ++m) K += km[m] * D[m] * D[m].transpose(), C += cm[m] * D[m] * D[m].transpose();
  for (int m = 0; m < 2; ++m) {
    const std::complex<double> i(0, 1);
    const Eigen::MatrixXcd H = (K.cast<std::complex<double>>() - Om[m] * Om[m] * M.cast<std::complex<double>>() +
                                i * Om[m] * C.cast<std::complex<double>>()).inverse();
    const Eigen::VectorXcd q = H * (D[m].cast<std::complex<double>>() * (km[m] + i * Om[m] * cm[m]) * ea[m]);
    const double expected = std::abs(D[m].cast<std::complex<double>>().dot(q));
    // the simulated deflection's amplitude at Omega_m: least squares on 1, sin and cos of both
    // mesh frequencies over [0.6, 1.0] s (whole periods of both)
    Eigen::MatrixXd A(0, 5);
    Eigen::VectorXd y(0);
    std::vector<double> rows;
    for (std::size_t k = 0; k < tr.size(); ++k) {
      const double t = tr.t_s[k];
      if (t < 0.6 - 1e-12) continue;
      A.conservativeResize(A.rows() + 1, 5);
      y.conservativeResize(y.size() + 1);
      A.row(A.rows() - 1) << 1, std::sin(Om[0] * t), std::cos(Om[0] * t), std::sin(Om[1] * t), std::cos(Om[1] * t);
      y(y.size() - 1) = tr.meshes[static_cast<std::size_t>(m)].x_rel_m[k];
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
    const double got = std::hypot(x(1 + 2 * m), x(2 + 2 * m));
    INFO("mesh " << m << ": simulated " << got * 1e6 << " um, frequency response " << expected * 1e6 << " um");
    CHECK(got == Approx(expected).epsilon(1e-4));  // the issue asks 0.5 %; the integration gives far better
  }
}

TEST_CASE("an undamped drivetrain with shafts and bearings keeps its energy", "[drivetrain]") {
  // a pinion on a bearing meshing with a gear on a bearing, a shaft from the gear to a flywheel;
  // the pinion held at rest (body drive, speed 0), every damping 0, no backlash, a two-sided
  // law, no TE, no TVMS: free vibration from an initial velocity keeps
  // E = q' M q' / 2 + sum k (D q)^2 / 2, with the rows written here from the geometry
  const std::string yaml = R"(
drivetrain:
  bodies:
    - {name: a, inertia_kg_m2: 0.03, mass_kg: 4.0}
    - {name: b, inertia_kg_m2: 0.1, mass_kg: 8.0}
    - {name: f, inertia_kg_m2: 0.2}
  shafts: [{name: s, from: b, to: f, stiffness_N_m_per_rad: 3.0e5}]
  bearings:
    - {body: a, stiffness_N_per_m: 8.0e8}
    - {body: b, stiffness_N_per_m: 6.0e8}
  meshes:
    - name: m
      pinion: a
      gear: b
      line_of_action_deg: 70
      geometry: {module_mm: 3, teeth_pinion: 25, teeth_gear: 50, pressure_angle_deg: 20}
      stiffness: {mean_N_per_m: 2.5e8}
      transmission_error: {amplitude_um: 0}
      contact: {law: linear, half_backlash_um: 0, damping_N_s_per_m: 0}
  drive: {body: a, kind: body}
task: {profile: constant, speed_rpm: 0, horizon_s: 0.05}
windows: {mid_start_s: 0, mid_end_s: 0.05, steady_start_s: 0}
learning: {trials: 0}
numerics: {rtol: 1.0e-10, atol_twist_rate_rad_per_s: 1.0e-10, atol_v_m_per_s: 1.0e-10}
)";
  // tight tolerances on every pair: this checks the equations, not the default tolerances (at
  // the defaults a free vibration like this one drifts by about 1e-4 in 0.05 s)
  const Config c = LoadConfigFromString(yaml, "energy.yaml");
  const auto sys = MakeSystem(c);
  const auto& dt = dynamic_cast<const Drivetrain&>(*sys);
  // q = [a.theta, a.x, a.y, b.theta, b.x, b.y, f.theta]
  const double ra = BaseRadius(3, 25), rb = BaseRadius(3, 50), phi = 70.0 * kPi / 180.0;
  Eigen::VectorXd mass(7);
  mass << 0.03, 4, 4, 0.1, 8, 8, 0.2;
  std::vector<std::pair<double, Eigen::VectorXd>> springs;
  Eigen::VectorXd d = Eigen::VectorXd::Zero(7);
  d << ra, std::cos(phi), std::sin(phi), -rb, -std::cos(phi), -std::sin(phi), 0;
  springs.push_back({2.5e8, d});
  d.setZero(), d(3) = 1, d(6) = -1, springs.push_back({3e5, d});
  for (int i : {1, 2}) d.setZero(), d(i) = 1, springs.push_back({8e8, d});
  for (int i : {4, 5}) d.setZero(), d(i) = 1, springs.push_back({6e8, d});
  auto energy = [&](const StateVector& x) {
    std::vector<double> q, qd;
    dt.Generalised(x, &q, &qd);
    const Eigen::Map<const Eigen::VectorXd> Q(q.data(), 7), V(qd.data(), 7);
    double e = 0.5 * V.dot(mass.asDiagonal() * V);
    for (const auto& [k, row] : springs) e += 0.5 * k * row.dot(Q) * row.dot(Q);
    return e;
  };
  StateVector x0 = sys->InitialState();
  REQUIRE(x0.size() == 14);  // six deflections (mesh, shaft, four bearing axes) and the task pair
  for (std::size_t i = 0; i + 2 < x0.size(); i += 2) x0[i + 1] = 0.01 * static_cast<double>(i / 2 + 1);
  TrialInput in;
  in.x0 = x0;
  const TrialOutcome o = RunTrial(c, "t", false, in);
  const double e0 = energy(x0), e1 = energy(o.result.final_state);
  CHECK(e0 > 0.0);
  CHECK(e1 == Approx(e0).epsilon(1e-6));
  // the pinion held: its angle stays the task's (0)
  CHECK(std::fabs(o.result.trace.bodies[0].theta_rad.back()) < 1e-15);
}
