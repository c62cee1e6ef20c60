// gearsim modes on the paper's pair against its closed form, and the invariants of any
// drivetrain's modes (one rigid-body mode, strain energy fractions summing to one).

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <algorithm>
#include <map>
#include <set>

#include "gearilc/experiments/modes.hpp"
#include "gearilc/experiments/trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the paper's pair has one mode at sqrt(k_m / m_eq), its strain energy in the mesh", "[modes]") {
  const double kPi = 3.141592653589793;
  const double rb = 3e-3 / 2.0 * std::cos(20.0 * kPi / 180.0), rp = 25 * rb, rg = 50 * rb;
  const double Jp = 0.0280625, Jg = 0.11225, m_eq = Jp * Jg / (Jp * rg * rg + Jg * rp * rp);
  const auto r = RunModes(testing::Nominal());
  REQUIRE(r.modes.size() == 2);
  CHECK(r.modes[0].frequency_Hz == 0.0);
  CHECK(r.modes[1].frequency_Hz == Approx(std::sqrt(2.5e8 / m_eq) / (2 * kPi)).epsilon(1e-12));
  CHECK(r.modes[1].damping_ratio == Approx(4783.0 / (2 * std::sqrt(2.5e8 * m_eq))).epsilon(1e-12));
  REQUIRE(r.modes[1].strain_energy.size() == 1);
  CHECK(r.modes[1].strain_energy[0].second == Approx(1.0));
  // the relative mode: pinion and gear turn against each other, J_p theta_p r_g = J_g theta_g r_p... in the
  // mass-orthogonal sense: J_p phi_p + J_g phi_g (r_p / r_g) = 0
  const auto& phi = r.modes[1].shape;
  CHECK(Jp * phi[0] + Jg * phi[1] * rp / rg == Approx(0.0).margin(1e-12));
  REQUIRE(r.meshes.size() == 1);
  CHECK(r.meshes[0].mesh_Hz_per_task_rpm == Approx(25.0 / 60.0));
  CHECK(r.task_max_rpm == Approx(1000.0).epsilon(1e-9));
}

TEST_CASE("a drivetrain's modes: one rigid-body mode, energy fractions summing to one", "[modes]") {
  const auto r = RunModes(LoadConfig(testing::SourcePath("configs/examples/two_stage.yaml")));
  int rigid = 0;
  for (const auto& m : r.modes) {
    if (m.frequency_Hz == 0.0) {
      ++rigid;
      continue;
    }
    double sum = 0.0;
    for (const auto& [name, f] : m.strain_energy) sum += f;
    CHECK(sum == Approx(1.0).epsilon(1e-12));
    CHECK(m.damping_ratio > 0.0);
  }
  CHECK(rigid == 1);
  REQUIRE(r.meshes.size() == 2);
  CHECK(r.meshes[1].mesh_Hz_per_task_rpm == Approx(20.0 * 0.5 / 60.0));  // p2 turns at half the motor's speed
}

// Lin and Parker (1999), written here from their equations (their coordinates: x, y and
// u = r theta for carrier, ring and sun; zeta, eta (radial, tangential) and u for each planet),
// with the example's numbers: the mesh, bearing and support deflections, K = sum k d d', M
// diagonal. gearsim builds the same system in its own coordinates (body angles, x-y
// translations, rows of its meshes and bearings), so the two share no code.
std::vector<double> LinParkerFrequencies(int N) {
  const double kPi = 3.141592653589793, a = 20.0 * kPi / 180.0;
  const double rs = 24e-3 * std::cos(a), rr = 66e-3 * std::cos(a), rn = 21e-3 * std::cos(a), rc = 45e-3;
  const int n = 9 + 3 * N;  // c: 0-2, r: 3-5, s: 6-8 (x, y, u); planet p: 9 + 3p .. (zeta, eta, u)
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd M(n);
  auto add = [&](double k, const std::vector<std::pair<int, double>>& d) {
    for (const auto& [i, ci] : d)
      for (const auto& [j, cj] : d) K(i, j) += k * ci * cj;
  };
  const double kb = 1e8, km = 5e8, kp = 1e8, k_ru = 3.846e6 / (rr * rr);
  M << 5.43, 5.43, 1.449e-2 / (rc * rc), 2.35, 2.35, 1.261e-2 / (rr * rr), 0.4, 0.4, 2.51e-4 / (rs * rs),
      Eigen::VectorXd::Zero(3 * N);
  for (int p = 0; p < N; ++p) M.segment(9 + 3 * p, 3) << 0.66, 0.66, 2.375e-4 / (rn * rn);
  for (int j = 0; j < 3; ++j) {  // the central members' bearings
    add(kb, {{3 * j, 1.0}});
    add(kb, {{3 * j + 1, 1.0}});
  }
  add(k_ru, {{5, 1.0}});  // the ring's torsional support
  for (int p = 0; p < N; ++p) {
    const double psi = 2.0 * kPi * p / N, ps = psi - a, pr = psi + a;
    const int z = 9 + 3 * p, e = z + 1, u = z + 2;
    add(km, {{6, -std::sin(ps)}, {7, std::cos(ps)}, {z, -std::sin(a)}, {e, -std::cos(a)}, {8, 1.0}, {u, 1.0}});
    add(km, {{3, -std::sin(pr)}, {4, std::cos(pr)}, {z, std::sin(a)}, {e, -std::cos(a)}, {5, 1.0}, {u, -1.0}});
    add(kp, {{0, std::cos(psi)}, {1, std::sin(psi)}, {z, -1.0}});
    add(kp, {{0, -std::sin(psi)}, {1, std::cos(psi)}, {2, 1.0}, {e, -1.0}});
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, Eigen::MatrixXd(M.asDiagonal()));
  std::vector<double> f;
  for (int i = 0; i < n; ++i) f.push_back(std::sqrt(std::max(0.0, eig.eigenvalues()(i))) / (2 * kPi));
  return f;
}

TEST_CASE("a planetary set's modes have Lin and Parker's structure and frequencies", "[modes][planetary]") {
  const Config c = LoadConfig(testing::SourcePath("configs/examples/planetary.yaml"));
  const auto r = RunModes(c);
  REQUIRE(r.modes.size() == 24);  // 3 central members and 5 planets, 3 coordinates each
  std::map<std::string, int> count;
  std::map<std::string, std::set<long>> distinct;
  for (const auto& m : r.modes) {
    ++count[m.kind];
    distinct[m.kind].insert(std::lround(m.frequency_Hz * 1e3));
  }
  // N = 5 equally spaced planets: 6 rotational modes (one the rigid-body mode), 6 pairs of
  // translational modes, N - 3 = 2 planet modes at each of 3 frequencies
  CHECK(count["rotational"] == 6);
  CHECK(count["translational"] == 12);
  CHECK(count["planet"] == 6);
  CHECK(count["mixed"] == 0);
  CHECK(distinct["rotational"].size() == 6);
  CHECK(distinct["translational"].size() == 6);
  CHECK(distinct["planet"].size() == 3);
  const int central = 9;  // carrier, ring and sun come first in the config: theta, x, y each
  for (std::size_t i = 0; i < r.modes.size(); ++i) {
    const auto& m = r.modes[i];
    if (m.kind == "rotational") CHECK(m.multiplicity == 1);
    if (m.kind == "translational" || m.kind == "planet") {
      CHECK(m.multiplicity == 2);
      // the pair's frequencies agree to 1e-9: its partner is the next or the last mode
      double gap = 1e300;
      for (std::size_t j : {i - 1, i + 1})
        if (j < r.modes.size() && r.modes[j].kind == m.kind)
          gap = std::min(gap, std::fabs(r.modes[j].frequency_Hz - m.frequency_Hz));
      CHECK(gap <= 1e-9 * m.frequency_Hz);
    }
    if (m.kind == "planet")
      for (int k = 0; k < central; ++k) CHECK(std::fabs(m.shape[static_cast<std::size_t>(k)]) < 1e-6);
  }
  // every mesh of a planet meshes at one frequency: with the ring held, Z_r per carrier turn
  // (the carrier is the drive body, so per task rpm 66 / 60 Hz), the sun's and the ring's alike
  REQUIRE(r.meshes.size() == 10);
  for (const auto& m : r.meshes) {
    INFO(m.name);
    CHECK(m.mesh_Hz_per_task_rpm == Approx(66.0 / 60.0).epsilon(1e-9));
  }
  // the frequencies against the eigen-solution of Lin and Parker's equations
  const std::vector<double> lp = LinParkerFrequencies(5);
  REQUIRE(lp.size() == r.modes.size());
  CHECK(r.modes[0].frequency_Hz == 0.0);
  CHECK(lp[0] < 1e-3);
  for (std::size_t i = 1; i < lp.size(); ++i) CHECK(r.modes[i].frequency_Hz == Approx(lp[i]).epsilon(1e-9));
}

namespace {
// the planetary example at a constant carrier speed with its meshes' stiffness constant and a
// TE of orders 1-5 on the sun's meshes alone (a linear, time-invariant set excited at each
// mesh order where it meets the sun); in_phase: no mesh phasing
Config SmoothPlanetary(bool in_phase, const std::vector<std::string>& more = {}) {
  // 1 s: the start's transients (each planet's own, its TE starting at its own phase) decay as
  // exp(-zeta w t), to 6e-7 by 0.7 s for the least damped mode (721 Hz, zeta 0.0045), away
  // from the mesh harmonics (660 k Hz) the checks fit
  std::vector<std::string> sets = {"task.profile=constant", "task.speed_rpm=600", "task.horizon_s=1.0",
                                   "learning.trials=0", "windows.mid_start_s=0.7", "windows.mid_end_s=1.0",
                                   "windows.steady_start_s=0.7"};
  const std::string at = "drivetrain.planetary_sets[0].";
  for (const char* mesh : {"sun_planet.", "ring_planet."}) {
    sets.push_back(at + mesh + "stiffness.harmonics=[]");
    sets.push_back(at + mesh + "transmission_error.amplitude_um=0");
  }
  // the sun's meshes alone carry a TE; the ring's are without
  sets.push_back(at + "sun_planet.transmission_error.harmonics=[{order: 1, amplitude_um: 2}, {order: 2, amplitude_um: 1.5}, "
                      "{order: 3, amplitude_um: 1}, {order: 4, amplitude_um: 0.8}, {order: 5, amplitude_um: 0.6}]");
  if (in_phase) sets.push_back(at + "phasing=in_phase");
  sets.insert(sets.end(), more.begin(), more.end());
  return LoadConfig(testing::SourcePath("configs/examples/planetary.yaml"), sets);
}

// the amplitude of the k-th harmonic of f (at k f0 Hz) over samples [a, b] of the grid, by
// least squares on its sine and cosine
double Harmonic(const std::vector<double>& y, double fs, double f0, int k, std::size_t a, std::size_t b) {
  const double w = 2.0 * 3.141592653589793 * f0 * k / fs;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(b - a), 3);
  Eigen::VectorXd v(static_cast<Eigen::Index>(b - a));
  for (std::size_t i = a; i < b; ++i) {
    const auto r = static_cast<Eigen::Index>(i - a);
    A(r, 0) = std::cos(w * static_cast<double>(i));
    A(r, 1) = std::sin(w * static_cast<double>(i));
    A(r, 2) = 1.0;
    v(r) = y[i];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(v);
  return std::hypot(c(0), c(1));
}
}  // namespace

TEST_CASE("planetary mesh phasing cancels the harmonics Parker and Lin predict in the sun's bearing force",
          "[modes][planetary]") {
  // Z_s = 24, N = 5 equally spaced planets, the sun's meshes phased by Z_s psi_n / 2 pi: the
  // k-th mesh harmonic of the net force on the sun survives only where k Z_s = +-1 mod N
  // (k = 1, 4); k = 2 and 3 cancel, and k = 5 (k Z_s = 0 mod N) is a pure torque. In phase,
  // equal forces at equally spaced planets: no harmonic is a net force.
  const double fs = 10000.0, f_mesh = 66.0 * 10.0;  // Z_r x the carrier's 10 rev/s, the ring held
  for (bool in_phase : {false, true}) {
    const Config c = SmoothPlanetary(in_phase);
    const TrialOutcome t = RunTrial(c, "baseline", false);
    const auto& tr = t.result.trace;
    const std::size_t a = 7000, b = 10000;  // 0.7-1.0 s: 198 mesh periods
    std::vector<double> Fx(tr.bodies[0].x_m.size());
    REQUIRE(tr.bodies[0].name == "sun");
    for (std::size_t i = 0; i < Fx.size(); ++i) Fx[i] = 1e8 * tr.bodies[0].x_m[i];
    for (int k = 1; k <= 5; ++k) {
      const double one_mesh = Harmonic(tr.meshes[0].F_mesh_N, fs, f_mesh, k, a, b);
      const double sun = Harmonic(Fx, fs, f_mesh, k, a, b);
      INFO((in_phase ? "in phase" : "phased") << ", harmonic " << k << ": sun " << sun << " N, one mesh " << one_mesh << " N");
      REQUIRE(one_mesh > 0.1);
      const bool survives = !in_phase && (k == 1 || k == 4);
      if (survives) CHECK(sun > 1e-2 * one_mesh);
      else CHECK(sun < 1e-6 * one_mesh);
    }
  }
}

TEST_CASE("identical, equally spaced planets share the load equally", "[modes][planetary]") {
  const Config c = SmoothPlanetary(true);
  const TrialOutcome t = RunTrial(c, "baseline", false);
  std::vector<double> mean;
  for (int p = 0; p < 5; ++p) {
    const auto& F = t.result.trace.meshes[static_cast<std::size_t>(2 * p)].F_mesh_N;  // sun_planet<p>
    double s = 0.0;
    for (std::size_t i = 7000; i <= 10000; ++i) s += F[i];
    mean.push_back(s / 3001.0);
  }
  const double avg = (mean[0] + mean[1] + mean[2] + mean[3] + mean[4]) / 5.0;
  INFO("mean sun-planet forces " << mean[0] << " " << mean[1] << " " << mean[2] << " " << mean[3] << " " << mean[4]);
  // the 100 N m on the sun over five planets at its 22.55 mm base radius: 887 N each (negative:
  // the mesh force's sign on the flank the load presses)
  CHECK(std::fabs(avg) == Approx(100.0 / (24e-3 * std::cos(20.0 * 3.141592653589793 / 180.0)) / 5.0).epsilon(1e-3));
  double spread = 0.0;
  for (double m : mean) spread = std::max(spread, std::fabs(m / avg - 1.0));
  CHECK(spread < 1e-9);
}

namespace {

// the planetary example at a constant 600 rpm over 0.3 s
Config SteadySet(const std::vector<std::string>& more) {
  std::vector<std::string> sets = {"task.profile=constant", "task.speed_rpm=600", "task.horizon_s=0.3",
                                   "learning.trials=0", "windows.mid_start_s=0.1", "windows.mid_end_s=0.3",
                                   "windows.steady_start_s=0.1"};
  sets.insert(sets.end(), more.begin(), more.end());
  return LoadConfig(testing::SourcePath("configs/examples/planetary.yaml"), sets);
}

// every mesh's DTE and force AC RMS of b within 1e-5 of a's
void CheckMeshesAgree(const TrialOutcome& a, const TrialOutcome& b) {
  REQUIRE(a.metrics.meshes.size() == 10);
  REQUIRE(b.metrics.meshes.size() == 10);
  for (std::size_t m = 0; m < 10; ++m) {
    INFO(a.metrics.meshes[m].name);
    const auto& x = a.metrics.meshes[m].metrics;
    const auto& y = b.metrics.meshes[m].metrics;
    CHECK(y.dte_ac_rms_um == Approx(x.dte_ac_rms_um).epsilon(1e-5));
    CHECK(y.mesh_force_ac_rms_kN == Approx(x.mesh_force_ac_rms_kN).epsilon(1e-5));
  }
}

}  // namespace

TEST_CASE("a planetary set's trial: RK4 agrees with CVODE on every mesh", "[modes][planetary]") {
  CheckMeshesAgree(RunTrial(SteadySet({}), "cvode", false), RunTrial(SteadySet({"numerics.integrator=rk4"}), "rk4", false));
}

namespace {

// the planetary example rattling: near the 721 Hz translational pair (620 rpm: 682 Hz mesh
// frequency), a 6 um TE and 30 N m on the sun, over 0.2 s
Config RattlingSet(const std::vector<std::string>& more) {
  const std::string at = "drivetrain.planetary_sets[0].";
  std::vector<std::string> sets = {"task.profile=constant", "task.speed_rpm=620", "task.horizon_s=0.2",
                                   "learning.trials=0", "windows.mid_start_s=0.05", "windows.mid_end_s=0.2",
                                   "windows.steady_start_s=0.05", "drivetrain.loads[0].torque_N_m=30",
                                   at + "sun_planet.transmission_error.amplitude_um=6",
                                   at + "ring_planet.transmission_error.amplitude_um=6"};
  sets.insert(sets.end(), more.begin(), more.end());
  return LoadConfig(testing::SourcePath("configs/examples/planetary.yaml"), sets);
}

// every mesh loses contact over 20 times, and each change of its contact state between two
// samples is bracketed by one of its own located events
void CheckEventsBracketContactChanges(const TrialOutcome& o) {
  const Trace& tr = o.result.trace;
  REQUIRE(tr.meshes.size() == 10);
  for (int m = 0; m < 10; ++m) {
    const auto& mt = tr.meshes[static_cast<std::size_t>(m)];
    INFO(mt.name);
    int own = 0, changes = 0, bracketed_all = 0;
    for (const Event& e : o.result.events) own += e.mesh == m && e.kind == EventKind::kContactLoss;
    for (std::size_t k = 1; k < mt.I_c.size(); ++k) {
      if (mt.I_c[k] == mt.I_c[k - 1]) continue;
      ++changes;
      bool bracketed = false;
      for (const Event& e : o.result.events)
        bracketed = bracketed || (e.mesh == m && e.kind != EventKind::kStageSwitch && e.t_s > tr.t_s[k - 1] &&
                                  e.t_s <= tr.t_s[k] + 1e-12);
      bracketed_all += bracketed;
    }
    CHECK(own > 20);
    CHECK(changes > 20);
    CHECK(bracketed_all == changes);
  }
}

}  // namespace

TEST_CASE("numerics.method=adams_newton: RK4's figures on a planetary set in fewer steps, events and all",
          "[modes][planetary]") {
  // the set's 6-13 kHz modes bound Adams' fixed-point iteration at h w_max ~ 0.8; Newton's
  // iteration lifts that bound (docs/planetary.md: 122k steps against 212k on the 2 s trial).
  // The figures are RK4's, an independent integrator, and in a rattling set every contact
  // change is bracketed by a located event, mesh by mesh
  const TrialOutcome fixed = RunTrial(SteadySet({}), "adams", false);
  const TrialOutcome newton = RunTrial(SteadySet({"numerics.method=adams_newton"}), "adams_newton", false);
  CheckMeshesAgree(newton, RunTrial(SteadySet({"numerics.integrator=rk4"}), "rk4", false));
  // not the fixed-point iteration (the same steps) nor BDF (0.92x of them on the 2 s trial)
  CHECK(static_cast<double>(newton.result.stats.steps) <= 0.7 * static_cast<double>(fixed.result.stats.steps));
  // a rattling set (chaotic: its event counts move by a few per cent with rtol, so they are
  // not compared): under Newton too, every mesh's contact changes are bracketed by that
  // mesh's located events
  CheckEventsBracketContactChanges(RunTrial(RattlingSet({"numerics.method=adams_newton"}), "rattle_newton", false));
}

TEST_CASE("a planet's position error raises the load-sharing factor, a floating sun lowers it again",
          "[modes][planetary]") {
  auto factor = [](const Config& c) {
    const TrialOutcome t = RunTrial(c, "baseline", false);
    REQUIRE(t.metrics.load_sharing.size() == 1);
    CHECK(t.metrics.load_sharing[0].first == "ps1");  // keyed by the set
    return t.metrics.load_sharing[0].second;
  };
  const double equal = factor(SmoothPlanetary(true));
  CHECK(std::fabs(equal - 1.0) < 1e-9);
  // planet 1's pin 20 um ahead: its meshes close first and carry more
  const std::string one_error = "drivetrain.planetary_sets[0].planets.position_error_um=[20, 0, 0, 0, 0]";
  const double error = factor(SmoothPlanetary(true, {one_error}));
  CHECK(error > 1.05);
  // the sun floating on a soft bearing (1e6 N/m against 1e8) moves to even the planets out
  const double floating = factor(SmoothPlanetary(true, {one_error, "drivetrain.bearings[0].stiffness_N_per_m=1e6"}));
  INFO("equal " << equal << ", 20 um error " << error << ", with a floating sun " << floating);
  CHECK(floating < error);
  CHECK(floating > 1.0);
}

TEST_CASE("a rattling planetary set: every mesh's contact changes are bracketed by that mesh's located events",
          "[modes][planetary]") {
  // near the 721 Hz translational pair (620 rpm: 682 Hz mesh frequency), a 6 um TE and 30 N m
  // on the sun: every mesh loses contact most of the time and re-engages hundreds of times
  const TrialOutcome o = RunTrial(RattlingSet({}), "rattle", false);
  CheckEventsBracketContactChanges(o);
  for (const auto& mm : o.metrics.meshes) {
    INFO(mm.name);
    CHECK(mm.metrics.contact_loss_pct > 10.0);
  }
}
