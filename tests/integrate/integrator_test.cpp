// Both integrators against closed forms and each other: equilibrium, the free linear
// oscillation, free flight across the gap (event time), and the CVODE traps: a root at the
// start of a segment, a root exactly at a stop time and a grid time, simultaneous roots,
// re-detection of the root just handled, chattering.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/metrics/metrics.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

const Numerics& WithIntegrator(Numerics* n, IntegratorKind kind) {
  n->integrator = kind;
  return *n;
}

// first located event of a kind, or -1
double FirstEvent(const TrialResult& r, EventKind kind) {
  for (const auto& e : r.events)
    if (e.kind == kind) return e.t_s;
  return -1.0;
}

}  // namespace

TEST_CASE("equilibrium: with TE, TVMS and speed terms off the state stays at x_bias", "[integrator]") {
  Config c = testing::Reduced();
  const Plant plant = MakePlant(c);
  for (auto kind : {IntegratorKind::kCvode, IntegratorKind::kRk4}) {
    Numerics n = c.numerics;
    if (kind == IntegratorKind::kRk4) n.rk4_step_s = 1e-5;  // the state is constant: any step
    const auto r = SimulateTrial(plant, c.sampling, WithIntegrator(&n, kind));
    double worst_um = 0.0;
    for (double x : r.trace.x_rel_m) worst_um = std::max(worst_um, std::fabs(x - 160e-6) * 1e6);
    CHECK(worst_um < 1e-6);
    CHECK(r.events.size() == 2);  // only the two stage switches
  }
}

TEST_CASE("free linear oscillation at sqrt(k / m_eq)", "[integrator]") {
  // linear two-sided law, no backlash, no damping: x_rel - x_bias oscillates at f_n
  Config c = testing::Reduced();
  c.terms.backlash = false;
  c.terms.contact_damping = false;
  c.gear.contact_law = "linear";
  const Plant plant = MakePlant(c);
  const double x_bias = plant.derived().x_bias_m;
  TrialInput in;
  in.x0 = StateVector{x_bias + 5e-6, 0.0, 0.0, 0.0};
  for (auto kind : {IntegratorKind::kCvode, IntegratorKind::kRk4}) {
    // amplitude conservation over 1500 periods needs tighter CVODE tolerances than the
    // default (which loses 0.7 % of a 5 um amplitude to atol_v = 1e-8 m/s)
    Numerics n = c.numerics.Tightened(100.0);
    n.rk4_step_s = c.numerics.rk4_step_s;
    const auto r = SimulateTrial(plant, c.sampling, WithIntegrator(&n, kind), in);
    // upward zero crossings of x - x_bias, interpolated linearly between samples
    std::vector<double> ups;
    const auto& x = r.trace.x_rel_m;
    for (std::size_t k = 1; k < x.size(); ++k) {
      const double a = x[k - 1] - x_bias, b = x[k] - x_bias;
      if (a < 0 && b >= 0) ups.push_back(r.trace.t_s[k - 1] + 1e-4 * a / (a - b));
    }
    REQUIRE(ups.size() > 1000);
    const double period = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
    const double f_n = plant.derived().natural_frequency_Hz;
    CHECK(1.0 / period == Approx(f_n).epsilon(1e-3));
    // the amplitude sqrt(dx^2 + (v / w)^2) is conserved without damping
    const double w = 2 * M_PI * f_n;
    for (std::size_t k = x.size() - 2000; k < x.size(); k += 97) {
      const double dx = x[k] - x_bias, v = r.trace.v_rel_m_per_s[k];
      REQUIRE(std::sqrt(dx * dx + v * v / (w * w)) == Approx(5e-6).epsilon(1e-4));
    }
  }
}

TEST_CASE("free flight across the gap: located event time against the closed form", "[integrator]") {
  // inside the dead zone with a constant load: x(t) = x0 + v0 t + F t^2 / (2 m)
  Config c = testing::Reduced();
  const Plant plant = MakePlant(c);
  const double m = plant.derived().equivalent_mass_kg, F = c.gear.static_load_N;
  const double b = c.gear.half_backlash_m;
  const double x0 = -100e-6, v0 = -0.05;  // moving away first, then pulled back by the load
  const double a = F / m;
  // x0 + v0 t + a t^2 / 2 = b
  const double t_star = (-v0 + std::sqrt(v0 * v0 + 2 * a * (b - x0))) / a;
  TrialInput in;
  in.x0 = StateVector{x0, v0, 0.0, 0.0};
  for (auto kind : {IntegratorKind::kCvode, IntegratorKind::kRk4}) {
    Numerics n = c.numerics;
    const auto r = SimulateTrial(plant, c.sampling, WithIntegrator(&n, kind), in);
    const double t_event = FirstEvent(r, EventKind::kReengagement);
    INFO("integrator " << (kind == IntegratorKind::kRk4 ? "rk4" : "cvode") << ", t* = " << t_star);
    CHECK(std::fabs(t_event - t_star) < 1e-9);
    // and inside the dead zone the trajectory is the parabola, with no force
    const long k_mid = static_cast<long>(0.5 * t_star * c.sampling.rate_Hz);
    const double t = r.trace.t_s[k_mid];
    CHECK(r.trace.x_rel_m[k_mid] == Approx(x0 + v0 * t + 0.5 * a * t * t).margin(1e-12));
    CHECK(r.trace.F_mesh_N[k_mid] == 0.0);
    CHECK(r.trace.I_c[k_mid] == 0);
    // the impact: approach velocity x'(t*) = v0 + a t* on the positive flank, energy m v^2 / 2
    const Event* hit = nullptr;
    for (const auto& e : r.events)
      if (e.kind == EventKind::kReengagement && !hit) hit = &e;
    REQUIRE(hit != nullptr);
    const double v_star = v0 + a * t_star;
    CHECK(hit->approach_velocity_m_per_s == Approx(v_star).epsilon(1e-6));
    CHECK(hit->impact_energy_J == Approx(0.5 * m * v_star * v_star).epsilon(2e-6));
    for (const auto& e : r.events)
      if (e.kind != EventKind::kReengagement && e.kind != EventKind::kFlankSwitch) REQUIRE(e.impact_energy_J == 0.0);
  }
}

TEST_CASE("a root exactly at a stop time and a grid time", "[integrator][traps]") {
  // no load, start at the centre: the gap boundary is reached exactly at t = 0.5 s, the
  // stage switch (a stop time, and grid sample 5000)
  Config c = testing::Reduced();
  c.gear.static_load_N = 1e-20;  // non-zero sign, negligible force
  const Plant plant = MakePlant(c);
  const double b = c.gear.half_backlash_m;
  TrialInput in;
  in.x0 = StateVector{0.0, b / 0.5, 0.0, 0.0};
  for (auto kind : {IntegratorKind::kCvode, IntegratorKind::kRk4}) {
    Numerics n = c.numerics;
    const auto r = SimulateTrial(plant, c.sampling, WithIntegrator(&n, kind), in);
    REQUIRE(r.trace.size() == 20001);
    const double t_event = FirstEvent(r, EventKind::kReengagement);
    CHECK(std::fabs(t_event - 0.5) < 1e-9);
    // after the contact the pair rebounds (spring-damper), so losses follow
    CHECK(FirstEvent(r, EventKind::kContactLoss) > 0.5);
  }
}

TEST_CASE("a root at the start of a segment is not lost or counted twice", "[integrator][traps]") {
  // start exactly on the positive boundary, moving in: contact must begin at t = 0
  Config c = testing::Reduced();
  const Plant plant = MakePlant(c);
  const double b = c.gear.half_backlash_m;
  TrialInput in;
  in.x0 = StateVector{b, 0.01, 0.0, 0.0};
  for (auto kind : {IntegratorKind::kCvode, IntegratorKind::kRk4}) {
    Numerics n = c.numerics;
    const auto r = SimulateTrial(plant, c.sampling, WithIntegrator(&n, kind), in);
    // the first sample after t = 0 is in contact on the positive flank with force
    CHECK(r.trace.I_c[1] == 1);
    CHECK(r.trace.F_mesh_N[1] > 0.0);
    // no two events of the same kind at the same instant
    for (std::size_t i = 1; i < r.events.size(); ++i) {
      const bool same = r.events[i].kind == r.events[i - 1].kind &&
                        std::fabs(r.events[i].t_s - r.events[i - 1].t_s) < 1e-12;
      CHECK_FALSE(same);
    }
  }
}

TEST_CASE("simultaneous roots: undamped separation crosses the gap and the clip together", "[integrator][traps]") {
  // with c_m = 0 the trial force k delta and the gap reach zero at the same instant
  Config c = testing::Reduced();
  c.terms.contact_damping = false;
  const Plant plant = MakePlant(c);
  TrialInput in;
  in.x0 = StateVector{180e-6, 0.0, 0.0, 0.0};  // 30 um compression under a 10 um preload: it bounces
  const auto r = SimulateTrial(plant, c.sampling, c.numerics, in);
  const auto n = r.EventCounts();
  CHECK(n[static_cast<int>(EventKind::kContactLoss)] > 0);
  // each loss is a single event, not a release (or a recovery) logged beside it
  CHECK(n[static_cast<int>(EventKind::kTensileRelease)] == 0);
  CHECK(n[static_cast<int>(EventKind::kForceRecovery)] == 0);
  CHECK(static_cast<long>(r.events.size()) == n[static_cast<int>(EventKind::kContactLoss)] +
                                                  n[static_cast<int>(EventKind::kReengagement)] +
                                                  n[static_cast<int>(EventKind::kStageSwitch)]);
  // the grid never shows force in the dead zone
  for (std::size_t k = 0; k < r.trace.size(); ++k)
    if (r.trace.I_c[k] == 0) REQUIRE(r.trace.F_mesh_N[k] == 0.0);
}

TEST_CASE("located events are strictly ordered and never re-detected", "[integrator][traps]") {
  const Config c = testing::Nominal();
  const auto r = SimulateTrial(MakePlant(c), c.sampling, c.numerics);
  REQUIRE(r.events.size() > 50);
  for (std::size_t i = 1; i < r.events.size(); ++i) {
    REQUIRE(r.events[i].t_s >= r.events[i - 1].t_s);
    const bool repeat = r.events[i].kind == r.events[i - 1].kind &&
                        r.events[i].t_s - r.events[i - 1].t_s < 1e-9;
    REQUIRE_FALSE(repeat);
  }
  // losses and engagements alternate: the mode changes are consistent
  int in_contact = 1;
  for (const auto& e : r.events) {
    if (e.kind == EventKind::kContactLoss) { REQUIRE(in_contact == 1); in_contact = 0; }
    if (e.kind == EventKind::kReengagement || (e.kind == EventKind::kFlankSwitch && in_contact == 0)) {
      REQUIRE(in_contact == 0);
      in_contact = 1;
    }
  }
}

TEST_CASE("chattering ends the trial with a clear report, not a hang", "[integrator][traps]") {
  Config c = testing::Nominal();
  // an event budget this tight is tripped by the nominal rattling in the transient
  c.numerics.chatter_window_s = 0.01;
  c.numerics.chatter_max_events = 4;
  for (auto kind : {IntegratorKind::kCvode, IntegratorKind::kRk4}) {
    Numerics n = c.numerics;
    n.rk4_step_s = 1e-5;
    try {
      SimulateTrial(MakePlant(c), c.sampling, WithIntegrator(&n, kind));
      FAIL("no chattering report");
    } catch (const SolverFailure& e) {
      const std::string what = e.what();
      CHECK(what.find("chattering") != std::string::npos);
      CHECK(what.find("at t = ") != std::string::npos);
      CHECK(what.find("x_rel") != std::string::npos);
      CHECK(e.t_s() > 0.0);
      CHECK(e.t_s() < 2.0);
    }
  }
}

TEST_CASE("a stage switch a hair off the grid still switches at its grid sample", "[integrator]") {
  Config c = testing::Nominal();
  c.task.accel_end_s = 0.5 + 1e-11;  // within the validator's round-off margin
  const auto r = SimulateTrial(MakePlant(c), c.sampling, c.numerics);
  double t_switch = -1;
  for (const auto& e : r.events)
    if (e.kind == EventKind::kStageSwitch) { t_switch = e.t_s; break; }
  CHECK(t_switch == Approx(0.5).margin(1e-12));
  // braking starts there: the speed falls after sample 5000
  CHECK(r.trace.omega_avg_rad_per_s[5100] < r.trace.omega_avg_rad_per_s[5000]);
}

TEST_CASE("a solver failure reports time and state", "[integrator]") {
  Config c = testing::Nominal();
  c.numerics.max_steps = 50;  // the trial's step budget runs out early in the first segment
  try {
    SimulateTrial(MakePlant(c), c.sampling, c.numerics);
    FAIL("no failure");
  } catch (const SolverFailure& e) {
    const std::string what = e.what();
    CHECK(what.find("step budget") != std::string::npos);
    CHECK(what.find("at t = ") != std::string::npos);
  }
}

TEST_CASE("zero-order hold: the held input acts between samples and moves the equilibrium", "[integrator]") {
  // the same in the three ways a held input is integrated: CVODE in split coordinates, CVODE
  // restarted at each input change, and RK4 (the last two through the plant's own F_c term)
  Config c = testing::Reduced();
  const Plant plant = MakePlant(c);
  TrialInput in;
  in.u_kN.assign(20001, 0.0);
  for (std::size_t k = 10000; k < in.u_kN.size(); ++k) in.u_kN[k] = 0.5;  // +0.5 kN from t = 1 s
  for (int way = 0; way < 3; ++way) {
    Numerics n = c.numerics;
    n.zoh_split = way == 0;
    if (way == 2) n.integrator = IntegratorKind::kRk4;
    const auto r = SimulateTrial(plant, c.sampling, n, in);
    INFO("way " << way);
    CHECK(r.trace.F_c_N[9999] == 0.0);
    CHECK(r.trace.F_c_N[10000] == 500.0);
    // before the step nothing moves; the mean afterwards is the new static deflection
    CHECK(r.trace.x_rel_m[10000] == Approx(160e-6).margin(1e-13));
    double mean = 0;
    for (std::size_t k = 15000; k < 20001; ++k) mean += r.trace.x_rel_m[k];
    mean /= 5001;
    CHECK(mean == Approx(160e-6 + 500.0 / 2.5e8).margin(0.05e-6));  // +2 um: the input pushes x_rel up
  }
}

TEST_CASE("absolute tolerances follow each pair's coordinate kind", "[integrator]") {
  Numerics n;
  n.atol_x_m = 1, n.atol_v_m_per_s = 2, n.atol_theta_rad = 3, n.atol_omega_rad_per_s = 4;
  n.atol_twist_rad = 5, n.atol_twist_rate_rad_per_s = 6;
  const auto atol = AbsoluteTolerances({CoordinateKind::kTwist, CoordinateKind::kLength, CoordinateKind::kAngle}, n);
  CHECK(atol == std::vector<double>{5, 6, 1, 2, 3, 4});
  // a shaft's twist is a twist pair in a drivetrain; the task pair an angle pair; meshes lengths
  const Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage.yaml"));
  const auto kinds = MakeSystem(c)->Kinds();
  REQUIRE(kinds.size() == 5);  // stage1, stage2, s1, s2, the task
  CHECK(kinds[0] == CoordinateKind::kLength);
  CHECK(kinds[1] == CoordinateKind::kLength);
  CHECK(kinds[2] == CoordinateKind::kTwist);
  CHECK(kinds[3] == CoordinateKind::kTwist);
  CHECK(kinds[4] == CoordinateKind::kAngle);
  // the twist keys belong to a drivetrain with shafts: a pair's resolved YAML, and so its
  // config hash, does not carry them (a batch folder made before them still resumes)
  CHECK(ToYaml(testing::Nominal()).find("atol_twist") == std::string::npos);
  CHECK(ToYaml(c).find("atol_twist_rate_rad_per_s") != std::string::npos);
  // tightened for --check with the rest
  const Numerics t = n.Tightened(10);
  CHECK(t.atol_twist_rad == Approx(0.5));
  CHECK(t.atol_twist_rate_rad_per_s == Approx(0.6));
}
