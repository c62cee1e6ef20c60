// The physics against closed forms, not against the code's other half: an undamped
// unilateral impact's duration, energy through hundreds of undamped impacts, a damped
// free decay, the two-sided law with backlash, the floored stiffness inside a full trial,
// the task's angle, and the steady response to TE excitation against the frequency
// response of the linear mesh oscillator. Each for CVODE and, where it is cheap, RK4.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

// no TE, no TVMS, no speed terms, no damping: x_rel alone, a particle and a spring
Config Undamped() {
  Config c = testing::Reduced();
  c.terms.contact_damping = false;
  return c;
}

std::vector<Event> Of(const TrialResult& r, EventKind kind) {
  std::vector<Event> v;
  for (const auto& e : r.events)
    if (e.kind == kind) v.push_back(e);
  return v;
}

Numerics Tight(const Config& c, IntegratorKind kind) {
  Numerics n = c.numerics.Tightened(100.0);
  n.rk4_step_s = c.numerics.rk4_step_s;
  n.integrator = kind;
  return n;
}

}  // namespace

TEST_CASE("an undamped unilateral impact lasts the closed-form time", "[closed_form][impact]") {
  // in contact: m d'' = F - k d with d = x - b; from d = 0 at speed v1 the contact ends
  // when d returns to 0: w t_c = 2 pi - 2 atan(v1 k / (w F)), pi / w as F -> 0
  const Config c = Undamped();
  const Plant plant = MakePlant(c);
  const double m = plant.derived().equivalent_mass_kg, k = c.gear.mesh_stiffness_N_per_m;
  const double F = c.gear.static_load_N, b = c.gear.half_backlash_m, w = std::sqrt(k / m);
  TrialInput in;
  // in the dead zone, toward the loaded flank; slow enough not to reach the other flank after
  const double v0 = 0.2;
  in.x0 = StateVector{0.0, v0, 0.0, 0.0};
  const double v1 = std::sqrt(v0 * v0 + 2.0 * F / m * b);
  const double t_c = (2.0 * M_PI - 2.0 * std::atan(v1 * k / (w * F))) / w;
  for (auto kind : {IntegratorKind::kCvode, IntegratorKind::kRk4}) {
    const Numerics n = Tight(c, kind);
    const auto r = SimulateTrial(plant, c.sampling, n, in);
    const auto in_contact = Of(r, EventKind::kReengagement), lost = Of(r, EventKind::kContactLoss);
    REQUIRE(in_contact.size() > 10);
    REQUIRE(lost.size() > 10);
    INFO((kind == IntegratorKind::kCvode ? "cvode" : "rk4") << ", closed form " << t_c);
    for (std::size_t i = 0; i < 10; ++i) CHECK(lost[i].t_s - in_contact[i].t_s == Approx(t_c).epsilon(1e-7));
    // and the contact time is not pi / w: the load matters, and the test can tell
    CHECK(std::fabs(t_c - M_PI / w) > 1e-6);
  }
}

TEST_CASE("energy is conserved through hundreds of undamped impacts", "[closed_form][energy]") {
  // E = m v^2 / 2 - F x + k (x - b)^2 / 2 while in contact; nothing in the model dissipates it.
  // RK4 at 1 us holds it to 1e-6. CVODE restarts at order 1 after every impact, and its Adams
  // start-up loses a little energy each time, in proportion to the tolerance: the drift is
  // numerical, and it must shrink as the tolerances tighten.
  const Config c = Undamped();
  const Plant plant = MakePlant(c);
  const double m = plant.derived().equivalent_mass_kg, k = c.gear.mesh_stiffness_N_per_m;
  const double F = c.gear.static_load_N, b = c.gear.half_backlash_m;
  TrialInput in;
  in.x0 = StateVector{0.0, 0.2, 0.0, 0.0};
  auto drift = [&](const Numerics& n, long* impacts) {
    const auto r = SimulateTrial(plant, c.sampling, n, in);
    const auto& tr = r.trace;
    auto energy = [&](std::size_t i) {
      const double x = tr.x_rel_m[i], v = tr.v_rel_m_per_s[i], d = std::max(0.0, x - b);
      return 0.5 * m * v * v - F * x + 0.5 * k * d * d;
    };
    double worst = 0.0;
    for (std::size_t i = 0; i < tr.size(); ++i) worst = std::max(worst, std::fabs(energy(i) - energy(0)));
    *impacts = static_cast<long>(Of(r, EventKind::kReengagement).size());
    return worst / (0.5 * m * 0.2 * 0.2);
  };
  long impacts = 0;
  Numerics rk4 = c.numerics;
  rk4.integrator = IntegratorKind::kRk4;
  CHECK(drift(rk4, &impacts) < 1e-6);
  CHECK(impacts > 300);
  const double d100 = drift(c.numerics.Tightened(100.0), &impacts), d1000 = drift(c.numerics.Tightened(1000.0), &impacts);
  INFO("cvode drift at tolerances / 100: " << d100 << ", / 1000: " << d1000);
  CHECK(d1000 < 1e-5);
  CHECK(d1000 < d100 / 5.0);
}

TEST_CASE("a damped free decay follows the closed form, log decrement included", "[closed_form][damping]") {
  // linear two-sided law, no backlash: x - x_eq = A e^(-z w t) (cos w_d t + z / sqrt(1 - z^2) sin w_d t)
  Config c = testing::Reduced();
  c.terms.backlash = false;
  c.gear.contact_law = "linear";
  const Plant plant = MakePlant(c);
  const double m = plant.derived().equivalent_mass_kg, k = c.gear.mesh_stiffness_N_per_m;
  const double cm = c.gear.contact_damping_N_s_per_m, w = std::sqrt(k / m), z = cm / (2.0 * std::sqrt(k * m));
  const double wd = w * std::sqrt(1.0 - z * z), x_eq = c.gear.static_load_N / k, A = 20e-6;
  TrialInput in;
  in.x0 = StateVector{x_eq + A, 0.0, 0.0, 0.0};
  const auto r = SimulateTrial(plant, c.sampling, Tight(c, IntegratorKind::kCvode), in);
  double worst = 0.0;
  for (std::size_t i = 0; i < 200; ++i) {
    const double t = r.trace.t_s[i];
    const double x = x_eq + A * std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
    worst = std::max(worst, std::fabs(r.trace.x_rel_m[i] - x));
  }
  CHECK(worst < 1e-11);  // of a 20 um amplitude
  // the log decrement between the first two maxima, 2 pi z / sqrt(1 - z^2)
  const double ratio = std::exp(-z * w * 2.0 * M_PI / wd);
  CHECK(ratio == Approx(std::exp(-2.0 * M_PI * 0.045 / std::sqrt(1 - 0.045 * 0.045))).epsilon(1e-3));
}

TEST_CASE("the two-sided law with backlash: flight between the flanks, force on each", "[closed_form][linear_law]") {
  // inside the dead zone toward the negative flank, fast enough to reach it against the load
  Config c = testing::Reduced();
  c.gear.contact_law = "linear";
  const Plant plant = MakePlant(c);
  const double m = plant.derived().equivalent_mass_kg, F = c.gear.static_load_N, b = c.gear.half_backlash_m;
  const double cm = c.gear.contact_damping_N_s_per_m;
  const double v0 = -1.0, a = F / m;
  TrialInput in;
  in.x0 = StateVector{0.0, v0, 0.0, 0.0};
  const auto r = SimulateTrial(plant, c.sampling, Tight(c, IntegratorKind::kCvode), in);
  // x = v0 t + a t^2 / 2 reaches -b first
  const double t_hit = (-v0 - std::sqrt(v0 * v0 - 2.0 * a * b)) / a;
  REQUIRE_FALSE(r.events.empty());
  CHECK(r.events[0].t_s == Approx(t_hit).epsilon(1e-9));
  CHECK(r.events[0].flank == -1);
  // on either flank the force is k (x_gap -+ b) + c x_gap', tensile too (it never releases)
  bool saw_negative = false, saw_tensile = false;
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    const int s = r.trace.s_c[i];
    if (s == 0) continue;
    const double expect = c.gear.mesh_stiffness_N_per_m * (r.trace.x_gap_m[i] - s * b) + cm * r.trace.v_rel_m_per_s[i];
    REQUIRE(r.trace.F_mesh_N[i] == Approx(expect).margin(1e-6));
    saw_negative = saw_negative || s < 0;
    saw_tensile = saw_tensile || r.trace.F_mesh_N[i] * s < 0;
  }
  CHECK(saw_negative);
  CHECK(saw_tensile);
}

TEST_CASE("the floored stiffness inside a full trial: k_t = max(k_raw, k_min) on the grid", "[closed_form][floor]") {
  Config c = testing::Nominal();
  c.gear.harmonics = {{1, 0.6 * c.gear.mesh_stiffness_N_per_m, 0.3}};  // dips to 0.4 k_m
  const Plant plant = MakePlant(c);
  const auto r = SimulateTrial(plant, c.sampling, c.numerics);
  const double k_min = 0.5 * c.gear.mesh_stiffness_N_per_m;
  long floored = 0;
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    // recomputed from the sampled state alone: phi_k = Z_p (theta + x / (r_p + r_g)), Eq. 5-7
    const double phi = plant.gear().teeth_pinion *
                       (r.trace.theta_avg_rad[i] + r.trace.x_rel_m[i] /
                                                       (plant.derived().base_radius_pinion_m + plant.derived().base_radius_gear_m));
    const double raw = c.gear.mesh_stiffness_N_per_m + 0.6 * c.gear.mesh_stiffness_N_per_m * std::cos(phi + 0.3);
    REQUIRE(r.trace.k_t_N_per_m[i] == Approx(std::max(raw, k_min)).epsilon(1e-9));
    floored += raw < k_min;
  }
  CHECK(floored > 1000);
  const auto n = r.EventCounts();
  CHECK(n[static_cast<int>(EventKind::kFloorEnter)] > 100);
  CHECK(std::labs(n[static_cast<int>(EventKind::kFloorEnter)] - n[static_cast<int>(EventKind::kFloorExit)]) <= 1);
}

TEST_CASE("theta_avg follows the task's closed-form angle", "[closed_form][task]") {
  const Config c = testing::Nominal();
  const auto r = RunTrial(c, "baseline", false).result;
  double worst = 0.0;
  for (std::size_t i = 0; i < r.trace.size(); ++i)
    worst = std::max(worst, std::fabs(r.trace.theta_avg_rad[i] - c.task.AngleAt(r.trace.t_s[i])));
  CHECK(worst < 1e-9);  // of about 50 rad
}

TEST_CASE("steady response to TE at constant speed: the frequency response of the mesh oscillator", "[closed_form][frf]") {
  // linear law, no backlash, no TVMS: m x'' = F - k (x - e) - c (x' - e'), e = e_a sin(W t + p)
  // X / e_a = sqrt(k^2 + (c W)^2) / sqrt((k - m W^2)^2 + (c W)^2) in the cruise stage
  Config c = testing::Nominal();
  c.terms.backlash = false;
  c.terms.tvms = false;
  c.terms.speed_resistance = false;
  c.gear.contact_law = "linear";
  for (double rpm : {200.0, 1200.0, 1795.0}) {  // below, near and at resonance (W = w_n near 1797 rpm)
    c.task.low_speed_rad_per_s = rpm * 2.0 * M_PI / 60.0;
    const Plant plant = MakePlant(c);
    const auto r = SimulateTrial(plant, c.sampling, c.numerics);
    const double m = plant.derived().equivalent_mass_kg, k = c.gear.mesh_stiffness_N_per_m;
    const double cm = c.gear.contact_damping_N_s_per_m, W = c.gear.teeth_pinion * c.task.low_speed_rad_per_s;
    const double expect = c.gear.te_amplitude_m * std::hypot(k, cm * W) / std::hypot(k - m * W * W, cm * W);
    // least squares of sin and cos at W over the last 0.5 s (transients decayed: 5 ms time constant)
    double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0, mean = 0;
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < r.trace.size(); ++i)
      if (r.trace.t_s[i] >= 1.5) idx.push_back(i), mean += r.trace.x_rel_m[i];
    mean /= static_cast<double>(idx.size());
    for (std::size_t i : idx) {
      const double ph = W * r.trace.t_s[i], s = std::sin(ph), co = std::cos(ph), y = r.trace.x_rel_m[i] - mean;
      ss += s * s, sc += s * co, cc += co * co, ys += y * s, yc += y * co;
    }
    const double det = ss * cc - sc * sc;
    const double as = (ys * cc - yc * sc) / det, ac = (yc * ss - ys * sc) / det;
    INFO(rpm << " rpm: fitted " << std::hypot(as, ac) * 1e6 << " um, closed form " << expect * 1e6 << " um");
    CHECK(std::hypot(as, ac) == Approx(expect).epsilon(2e-3));
  }
}

TEST_CASE("a grazing contact shorter than a step: a documented limit that max_step controls", "[closed_form][graze]") {
  // free flight against the load up to an apex 10 pm past the gap surface: the gap witness is
  // positive for about 0.6 us. A root finder that checks signs at step ends (CVODE, and the
  // driver's check for RK4) cannot see a graze that starts and ends inside one step:
  // numerics.max_step_s bounds how short a contact can be and still be seen.
  Config c = testing::Reduced();
  c.gear.static_load_N = -2500.0;  // the load pulls toward the negative flank
  c.task.horizon_s = 0.01;
  c.task.accel_end_s = 0.004;
  c.task.brake_end_s = 0.008;
  c.windows = {0.0, 0.01, 0.005};
  c.learning.window_start_s = 0.0;
  c.learning.window_end_s = 0.01;
  c.learning.window_ramp_s = 0.001;
  const Plant plant = MakePlant(c);
  const double a = 2500.0 / plant.derived().equivalent_mass_kg, b = c.gear.half_backlash_m, eps = 1e-11;
  TrialInput in;
  in.x0 = StateVector{0.0, std::sqrt(2.0 * a * (b + eps)), 0.0, 0.0};  // apex at b + eps
  const double t_apex = in.x0->at(1) / a;
  auto contacts = [&](double max_step) {
    Numerics n = c.numerics;
    n.max_step_s = max_step;
    const auto r = SimulateTrial(plant, c.sampling, n, in);
    std::vector<double> t;
    for (const auto& e : r.events)
      if (e.kind == EventKind::kReengagement && e.flank == 1) t.push_back(e.t_s);  // not the loaded flank later
    return t;
  };
  CHECK(contacts(1e-4).empty());  // the default step (one sample) steps over it
  const auto seen = contacts(1e-7);
  REQUIRE(seen.size() == 1);      // a step below the graze's length finds it, once
  CHECK(seen[0] == Approx(t_apex).margin(1e-6));
}
