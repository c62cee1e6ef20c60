// A trial advanced by its caller (integrate/stepped_trial.hpp) against the whole-trial
// driver: the same plant and held input, integrated in steps of one sample, ten samples or
// all at once, gives SimulateTrial's DTE and mesh force (the stepper stops at other times,
// so to the integrator's tolerance, not bit for bit) and its located events; an input
// applied one sample late would move the DTE by ~0.2 um here, far outside the bounds.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/metrics/metrics.hpp"
#include "gearilc/integrate/stepped_trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

// a 0.6 s task: the three stages and windows scaled into it
const std::vector<std::string> kShort = {"task.horizon_s=0.6", "task.accel_end_s=0.2", "task.brake_end_s=0.4",
                                         "windows.mid_start_s=0.2", "windows.mid_end_s=0.3",
                                         "windows.steady_start_s=0.45", "learning.window_start_s=0.1",
                                         "learning.window_end_s=0.55"};

double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

long Count(const std::vector<Event>& events, EventKind kind) {
  long n = 0;
  for (const auto& e : events) n += e.kind == kind;
  return n;
}

// a learned input's shape: 0.3 kN at 300 Hz over the middle of the task, 0 elsewhere
std::vector<double> Sine(const Config& c) {
  const long n = std::lround(c.task.horizon_s * c.sampling.rate_Hz);
  std::vector<double> u(static_cast<std::size_t>(n) + 1, 0.0);
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / c.sampling.rate_Hz;
    if (t >= 0.2 && t <= 1.6) u[static_cast<std::size_t>(k)] = 0.3 * std::sin(2 * M_PI * 300.0 * t);
  }
  return u;
}

// the input held over every communication step of `every` samples
std::vector<double> HeldEvery(std::vector<double> u, long every) {
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = u[k - k % static_cast<std::size_t>(every)];
  return u;
}

// drive a stepped trial with u in communication steps of `every` samples
void Drive(SteppedTrial* s, const std::vector<double>& u, long every) {
  for (long k = 0; k < s->last_sample(); k += every) {
    const double v = u.empty() ? 0.0 : u[static_cast<std::size_t>(k)];
    s->SetInput(std::span<const double>(&v, 1));
    s->AdvanceTo(std::min(k + every, s->last_sample()));
  }
}

}  // namespace

TEST_CASE("a stepped trial with a held input is SimulateTrial's trial", "[stepped_trial]") {
  const std::string rtol = GENERATE(std::string("1e-8"), std::string("1e-10"));
  const Config c = LoadConfig(testing::SourcePath("configs/nominal.yaml"), {"numerics.rtol=" + rtol});
  const auto system = MakeSystem(c);
  const std::vector<double> sine = Sine(c);
  for (long every : {1L, 10L, 20000L}) {
    for (bool held : {false, true}) {
      const std::vector<double> u = held ? HeldEvery(sine, every) : std::vector<double>{};
      TrialInput in;
      in.u_kN = u;
      const TrialResult ref = SimulateTrial(*system, c.sampling, c.numerics, in);
      SteppedTrial s(*system, c.sampling, c.numerics);
      REQUIRE(s.trace().size() == 1);  // sample 0 before any advance
      CHECK(s.trace().x_rel_m[0] == ref.trace.x_rel_m[0]);
      Drive(&s, u, every);
      const Trace& t = s.trace();
      INFO("rtol " << rtol << ", every " << every << " samples, input " << (held ? "held sine" : "none"));
      REQUIRE(t.size() == ref.trace.size());
      CHECK(MaxAbsDiff(t.t_s, ref.trace.t_s) == 0.0);
      CHECK(MaxAbsDiff(t.x_rel_m, ref.trace.x_rel_m) < 2e-9);  // m, against a DTE of ~15 um AC
      CHECK(MaxAbsDiff(t.F_mesh_N, ref.trace.F_mesh_N) < 0.5);  // N, against ~560 N AC
      CHECK(std::fabs(AcRms(t.x_rel_m) / AcRms(ref.trace.x_rel_m) - 1.0) < 1e-6);
      // the force's floor: this trial with the same input decided sample by sample (the
      // next test) differs from SimulateTrial's by 1.7e-6 at rtol 1e-8 and 7e-7 at 1e-10; the
      // impacts amplify differences in where the stepper stops, so it does not fall with rtol
      CHECK(std::fabs(AcRms(t.F_mesh_N) / AcRms(ref.trace.F_mesh_N) - 1.0) < 3e-6);
      CHECK(t.I_c == ref.trace.I_c);
      if (held) CHECK(MaxAbsDiff(t.F_c_N, ref.trace.F_c_N) == 0.0);  // the held input, recorded per sample
      for (EventKind k : {EventKind::kContactLoss, EventKind::kReengagement, EventKind::kStageSwitch})
        CHECK(Count(s.events(), k) == Count(ref.events, k));
    }
  }
}

// the input decided sample by sample, as an online controller decides it
class Replay : public OnlineController {
 public:
  explicit Replay(const std::vector<double>* u) : u_(u) {}
  void Reset() override {}
  void Act(long k, double, const MeshState&, HeldInput* held) override {
    held->F_c_N = 1000.0 * (*u_)[static_cast<std::size_t>(k)];
  }

 private:
  const std::vector<double>* u_;
};

TEST_CASE("stepped a sample at a time with a new input at each, a trial is the online controller's, bit for bit",
          "[stepped_trial]") {
  const Config c = testing::Nominal();
  const auto system = MakeSystem(c);
  // a sine over the whole task, no two samples alike (an input that stays runs ahead: the
  // next test)
  std::vector<double> u(static_cast<std::size_t>(std::lround(c.task.horizon_s * c.sampling.rate_Hz)) + 1);
  for (std::size_t k = 0; k < u.size(); ++k)
    u[k] = 0.3 * std::sin(2 * M_PI * 300.0 * static_cast<double>(k) / c.sampling.rate_Hz + 0.5);
  Replay replay(&u);
  TrialInput in;
  in.controller = &replay;
  const TrialResult ref = SimulateTrial(*system, c.sampling, c.numerics, in);
  SteppedTrial s(*system, c.sampling, c.numerics);
  Drive(&s, u, 1);
  CHECK(s.trace().x_rel_m == ref.trace.x_rel_m);
  CHECK(s.trace().F_mesh_N == ref.trace.F_mesh_N);
  REQUIRE(s.events().size() == ref.events.size());
  for (std::size_t i = 0; i < ref.events.size(); ++i) CHECK(s.events()[i].t_s == ref.events[i].t_s);
  CHECK(s.rollbacks() == 0);
}

TEST_CASE("while its input stays, a stepped trial does not stop between advances", "[stepped_trial]") {
  const Config c = testing::Nominal();
  const auto system = MakeSystem(c);
  SECTION("no input: SimulateTrial's trial, bit for bit, whatever the communication step") {
    // the steps cross the advances' ends as SimulateTrial's do; a trial that stopped at each
    // end would take other steps and give other bits (the mutant "never runs ahead")
    const TrialResult ref = SimulateTrial(*system, c.sampling, c.numerics, TrialInput{});
    for (long every : {1L, 7L, 100L}) {
      INFO("every " << every << " samples");
      SteppedTrial s(*system, c.sampling, c.numerics);
      Drive(&s, {}, every);
      CHECK(s.trace().x_rel_m == ref.trace.x_rel_m);
      CHECK(s.trace().F_mesh_N == ref.trace.F_mesh_N);
      REQUIRE(s.events().size() == ref.events.size());
      for (std::size_t i = 0; i < ref.events.size(); ++i) CHECK(s.events()[i].t_s == ref.events[i].t_s);
      CHECK(s.rollbacks() == 0);
    }
  }
  SECTION("an input held over 200 samples, set every 10: back to the advance's end at each change") {
    // also with steps of up to ten samples, so a held step spans samples past its advance's end
    Numerics n = c.numerics;
    n.max_step_s = GENERATE(1e-4, 1e-3);
    INFO("max_step_s " << n.max_step_s);
    const std::vector<double> u = HeldEvery(Sine(c), 200);
    TrialInput in;
    in.u_kN = u;
    const TrialResult ref = SimulateTrial(*system, c.sampling, n, in);
    SteppedTrial s(*system, c.sampling, n);
    Drive(&s, u, 10);
    // an advance rolls back the step held past its start when its input changed and the last
    // advance's had stayed (the first advance's "last" is the initial 0), unless that one ended
    // at a stage switch (0.5 and 0.8 s), where the stepper stops anyway
    const long k_accel = std::lround(c.task.accel_end_s * c.sampling.rate_Hz);
    const long k_brake = std::lround(c.task.brake_end_s * c.sampling.rate_Hz);
    long expected = 0;
    double before = 0.0, last = 0.0;
    for (long k = 0; k < s.last_sample(); k += 10) {
      const double v = u[static_cast<std::size_t>(k)];
      if (v != last && last == before && k > 0 && k != k_accel && k != k_brake) ++expected;
      before = last, last = v;
    }
    REQUIRE(expected > 50);  // the sine's 70 levels and its two ends, less the two switches
    CHECK(s.rollbacks() == expected);
    const Trace& t = s.trace();
    REQUIRE(t.size() == ref.trace.size());
    CHECK(MaxAbsDiff(t.x_rel_m, ref.trace.x_rel_m) < 2e-9);
    CHECK(std::fabs(AcRms(t.x_rel_m) / AcRms(ref.trace.x_rel_m) - 1.0) < 1e-6);
    CHECK(std::fabs(AcRms(t.F_mesh_N) / AcRms(ref.trace.F_mesh_N) - 1.0) < 3e-6);
    CHECK(t.I_c == ref.trace.I_c);
    CHECK(MaxAbsDiff(t.F_c_N, ref.trace.F_c_N) == 0.0);
    for (EventKind k : {EventKind::kContactLoss, EventKind::kReengagement, EventKind::kStageSwitch})
      CHECK(Count(s.events(), k) == Count(ref.events, k));
  }
}

TEST_CASE("a stepped trial drives several actuators in direct coordinates", "[stepped_trial]") {
  Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"), kShort);
  const auto system = MakeSystem(c);
  REQUIRE(system->input_count() == 4);
  const long n = std::lround(c.task.horizon_s * c.sampling.rate_Hz);
  // a step of each actuator at its own sample, in kilo-units (kN, kN m)
  const std::vector<double> level = {0.2, -0.1, 0.01, -0.005};
  const std::vector<long> at = {1000, 2000, 3000, 4000};
  TrialInput in;
  in.u_kN.assign(static_cast<std::size_t>(n) + 1, 0.0);
  in.more_inputs.assign(3, std::vector<double>(static_cast<std::size_t>(n) + 1, 0.0));
  for (std::size_t a = 0; a < 4; ++a)
    for (long k = at[a]; k <= n; ++k) (a == 0 ? in.u_kN : in.more_inputs[a - 1])[static_cast<std::size_t>(k)] = level[a];
  const TrialResult ref = SimulateTrial(*system, c.sampling, c.numerics, in);
  SteppedTrial s(*system, c.sampling, c.numerics);
  REQUIRE(s.input_count() == 4);
  for (long k = 0; k < n; k += 5) {
    std::vector<double> u(4, 0.0);
    for (std::size_t a = 0; a < 4; ++a) u[a] = k >= at[a] ? level[a] : 0.0;
    s.SetInput(u);
    s.AdvanceTo(k + 5);
  }
  REQUIRE(s.trace().meshes.size() == 2);
  for (std::size_t m = 0; m < 2; ++m) {
    INFO("mesh " << m);
    CHECK(MaxAbsDiff(s.trace().meshes[m].x_rel_m, ref.trace.meshes[m].x_rel_m) < 2e-9);
    CHECK(s.trace().meshes[m].I_c == ref.trace.meshes[m].I_c);
  }
}

TEST_CASE("the flat trace's F_c is the line-of-action force on the controlled mesh, whatever the actuators' order",
          "[stepped_trial]") {
  // two_stage_learning's actuators: loa1 on stage1, loa2 on stage2, then two body torques. With
  // stage2 the controlled mesh, input 0 (loa1) acts on the other mesh: F_c and the shaft torques
  // from it are loa2's; with stage1 they are loa1's, as before
  for (const std::string mesh : {"stage1", "stage2"}) {
    std::vector<std::string> sets = kShort;
    sets.push_back("learning.mesh=" + mesh);
    const Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"), sets);
    const auto system = MakeSystem(c);
    const long n = std::lround(c.task.horizon_s * c.sampling.rate_Hz);
    TrialInput in;
    in.u_kN.assign(static_cast<std::size_t>(n) + 1, 0.2);  // kN on stage1
    in.more_inputs = {std::vector<double>(static_cast<std::size_t>(n) + 1, -0.1),   // kN on stage2
                      std::vector<double>(static_cast<std::size_t>(n) + 1, 0.01),   // kN m on the motor
                      std::vector<double>(static_cast<std::size_t>(n) + 1, -0.005)};
    const TrialResult r = SimulateTrial(*system, c.sampling, c.numerics, in);
    const double F = mesh == "stage1" ? 200.0 : -100.0;
    const auto [r_p, r_g] = system->ControlledRadii();
    INFO("controlled mesh " << mesh);
    REQUIRE(r.trace.F_c_N.size() == static_cast<std::size_t>(n) + 1);
    for (std::size_t k = 0; k < r.trace.F_c_N.size(); k += 97) {
      CHECK(r.trace.F_c_N[k] == F);
      CHECK(r.trace.T_pinion_N_m[k] == r_p * F);
      CHECK(r.trace.T_gear_N_m[k] == r_g * F);
    }
  }
}

TEST_CASE("the RK4 cross-check steps as CVODE does", "[stepped_trial]") {
  Config c = LoadConfig(testing::SourcePath("configs/nominal.yaml"), kShort);
  const auto system = MakeSystem(c);
  const std::vector<double> u = HeldEvery(Sine(c), 10);
  SteppedTrial cv(*system, c.sampling, c.numerics);
  Drive(&cv, u, 10);
  Numerics rk = c.numerics;
  rk.integrator = IntegratorKind::kRk4;
  SteppedTrial r4(*system, c.sampling, rk);
  Drive(&r4, u, 10);
  CHECK(MaxAbsDiff(cv.trace().x_rel_m, r4.trace().x_rel_m) < 1e-8);
  CHECK(Count(cv.events(), EventKind::kContactLoss) == Count(r4.events(), EventKind::kContactLoss));
}

TEST_CASE("a stepped trial refuses what it cannot do", "[stepped_trial]") {
  const Config c = testing::Nominal();
  const auto system = MakeSystem(c);
  SteppedTrial s(*system, c.sampling, c.numerics);
  CHECK(s.last_sample() == 20000);
  CHECK_THROWS_AS(s.AdvanceTo(0), std::invalid_argument);
  CHECK_THROWS_AS(s.AdvanceTo(20001), std::invalid_argument);
  const std::vector<double> two = {0.0, 1.0};
  CHECK_THROWS_AS(s.SetInput(two), std::invalid_argument);
  const double nan = std::nan("");
  CHECK_THROWS_AS(s.SetInput(std::span<const double>(&nan, 1)), std::invalid_argument);
  s.AdvanceTo(10);
  CHECK_THROWS_AS(s.AdvanceTo(10), std::invalid_argument);
  CHECK(s.sample() == 10);
  CHECK(s.trace().size() == 11);
}
