// The FMU's variables and one instance (io/fmu_model.hpp): the config's plant keys as
// parameters, an input per actuator, outputs per mesh; a parameter set before
// initialisation is the config with that --set; steps off the grid, past the horizon or out
// of order are refused and change nothing; the outputs after the last step are the trial's.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/io/fmu_model.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

const FmuVariable* Find(const std::vector<FmuVariable>& vars, const std::string& name) {
  for (const auto& v : vars)
    if (v.name == name) return &v;
  return nullptr;
}

std::vector<std::string> Names(const std::vector<FmuVariable>& vars, FmuCausality c) {
  std::vector<std::string> n;
  for (const auto& v : vars)
    if (v.causality == c) n.push_back(v.name);
  return n;
}

unsigned Vr(const FmuModel& m, const std::string& name) {
  const FmuVariable* v = Find(m.variables(), name);
  REQUIRE(v);
  return v->value_reference;
}

long Count(const std::vector<Event>& events, EventKind kind) {
  long n = 0;
  for (const auto& e : events) n += e.kind == kind;
  return n;
}

}  // namespace

TEST_CASE("the paper's pair: its keys as parameters, u_kN in, five outputs", "[fmu_model]") {
  const Config c = testing::Nominal();
  const auto vars = FmuVariables(c);
  for (std::size_t i = 0; i < vars.size(); ++i) CHECK(vars[i].value_reference == i);
  CHECK(Names(vars, FmuCausality::kInput) == std::vector<std::string>{"u_kN"});
  CHECK(Names(vars, FmuCausality::kOutput) ==
        std::vector<std::string>{"dte_um", "mesh_force_kN", "contact", "contact_losses", "reengagements"});
  const FmuVariable* b = Find(vars, "contact.half_backlash_um");
  REQUIRE(b);
  CHECK(b->causality == FmuCausality::kParameter);
  CHECK(b->start == 150.0);
  CHECK(b->unit == "um");
  CHECK(!b->description.empty());
  REQUIRE(Find(vars, "gear.teeth_pinion"));
  CHECK(Find(vars, "gear.teeth_pinion")->type == FmuType::kInteger);
  REQUIRE(Find(vars, "stiffness.harmonics[1].phase_rad"));
  CHECK(Find(vars, "stiffness.harmonics[1].phase_rad")->start == -0.025);
  CHECK(Find(vars, "task.horizon_s"));
  CHECK(Find(vars, "sampling.rate_Hz"));
  // the experiments' and writers' keys are not the plant's
  for (const auto& v : vars)
    for (const char* section : {"learning.", "output.", "perturb.", "windows.", "check.", "compare."})
      CHECK(v.name.rfind(section, 0) != 0);
}

TEST_CASE("a drivetrain: an input per actuator, outputs per mesh by name", "[fmu_model]") {
  const Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"));
  const auto vars = FmuVariables(c);
  CHECK(Names(vars, FmuCausality::kInput) ==
        std::vector<std::string>{"loa1.u_kN", "loa2.u_kN", "motor.T_N_m", "aux2.T_N_m"});
  CHECK(Find(vars, "motor.T_N_m")->to_kilo == 1e-3);
  const auto out = Names(vars, FmuCausality::kOutput);
  REQUIRE(out.size() == 10);
  CHECK(out[0] == "stage1.dte_um");
  CHECK(out[5] == "stage2.dte_um");
  CHECK(Find(vars, "drivetrain.meshes[1].contact.half_backlash_um"));
  CHECK(!Find(vars, "contact.half_backlash_um"));  // the pair's sections do not apply to a drivetrain
}

TEST_CASE("an instance: parameters, steps and outputs", "[fmu_model]") {
  const std::string yaml = testing::ReadSource("configs/nominal.yaml");
  FmuModel m(yaml, testing::SourcePath("configs/nominal.yaml"));
  const unsigned damping = Vr(m, "contact.damping_N_s_per_m"), u = Vr(m, "u_kN"), dte = Vr(m, "dte_um");
  // before initialisation an output is sample 0 of the trial the parameters describe
  const double dte0 = m.Get(dte);
  CHECK(dte0 == Approx(1e6 * MakeSystem(testing::Nominal())->InitialState()[0]).margin(1e-12));
  CHECK_THROWS_AS(m.Set(dte, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(m.Set(Vr(m, "gear.teeth_pinion"), 25.5), std::invalid_argument);
  CHECK_THROWS_AS(m.Set(999999, 1.0), std::invalid_argument);
  m.Set(Vr(m, "contact.half_backlash_um"), 140.0);
  CHECK(m.Get(dte) != dte0);  // the preview follows the parameters: x_rel(0) sits on the shifted flank
  m.Set(Vr(m, "contact.half_backlash_um"), 150.0);
  CHECK(m.Get(dte) == dte0);
  m.Set(damping, 6000.0);
  CHECK(m.Get(damping) == 6000.0);
  m.Initialize(2.0);
  CHECK(m.config().gear.contact_damping_N_s_per_m == 6000.0);
  CHECK_THROWS_AS(m.Set(damping, 5000.0), std::invalid_argument);  // fixed once initialised
  // the reference: the same config with the same --set, the input held per sample
  const Config ref_cfg = LoadConfig(testing::SourcePath("configs/nominal.yaml"), {"contact.damping_N_s_per_m=6000"});
  const long n = 20000;
  TrialInput in;
  in.u_kN.assign(n + 1, 0.0);
  for (long k = 4000; k < 12000; ++k) in.u_kN[static_cast<std::size_t>(k)] = 0.2 * std::sin(2 * M_PI * k / 50.0);
  const TrialResult ref = SimulateTrial(*MakeSystem(ref_cfg), ref_cfg.sampling, ref_cfg.numerics, in);
  CHECK(m.Get(dte) == Approx(1e6 * ref.trace.x_rel_m[0]).margin(1e-12));
  // refused steps change nothing
  CHECK_THROWS_AS(m.DoStep(0.0, 1.5e-4), std::invalid_argument);  // not whole samples
  CHECK_THROWS_AS(m.DoStep(1e-4, 1e-4), std::invalid_argument);   // not the FMU's time
  CHECK_THROWS_AS(m.DoStep(0.0, 2.1), std::invalid_argument);     // past the horizon
  CHECK(m.time_s() == 0.0);
  double worst = 0;
  for (long k = 0; k < n; ++k) {
    m.Set(u, in.u_kN[static_cast<std::size_t>(k)]);
    // the master's time as a sum of steps: its round-off grows with the steps (1e-10 relative
    // is 2e-6 samples at the end, past an absolute tolerance of 1e-6)
    m.DoStep(static_cast<double>(k) * 1e-4 * (1 + 1e-10), 1e-4 * (1 + 1e-12));
    worst = std::max(worst, std::fabs(m.Get(dte) - 1e6 * ref.trace.x_rel_m[static_cast<std::size_t>(k + 1)]));
  }
  CHECK(worst < 2e-3);  // um
  CHECK(m.time_s() == Approx(2.0));
  CHECK(m.Get(Vr(m, "contact_losses")) == static_cast<double>(Count(ref.events, EventKind::kContactLoss)));
  CHECK(m.Get(Vr(m, "reengagements")) == static_cast<double>(Count(ref.events, EventKind::kReengagement) +
                                                               Count(ref.events, EventKind::kFlankSwitch)));
  CHECK(m.Get(Vr(m, "contact")) == ref.trace.I_c.back());
  CHECK(m.Get(Vr(m, "mesh_force_kN")) == Approx(1e-3 * ref.trace.F_mesh_N.back()).margin(1e-3));
  CHECK_THROWS_AS(m.DoStep(2.0, 1e-4), std::invalid_argument);
  // reset: the start values again, and the same trial as a fresh instance, bit for bit
  m.Reset();
  CHECK(m.Get(damping) == 4783.0);
  CHECK(!m.initialized());
  m.Initialize(0.0);
  FmuModel fresh(yaml, testing::SourcePath("configs/nominal.yaml"));
  fresh.Initialize(0.0);
  for (long k = 0; k < 3000; ++k) {
    m.DoStep(k * 1e-4, 1e-4);
    fresh.DoStep(k * 1e-4, 1e-4);
  }
  CHECK(m.Get(dte) == fresh.Get(dte));
}

TEST_CASE("a bad parameter is the config's error, with its key path", "[fmu_model]") {
  FmuModel m(testing::ReadSource("configs/nominal.yaml"), "nominal.yaml");
  m.Set(Vr(m, "contact.half_backlash_um"), -1.0);
  try {
    m.Initialize(0.0);
    FAIL("a negative half backlash was taken");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("contact.half_backlash_um") != std::string::npos);
  }
  CHECK(!m.initialized());
  FmuModel late(testing::ReadSource("configs/nominal.yaml"), "nominal.yaml");
  CHECK_THROWS_AS(late.Initialize(3.0), ConfigError);  // a stop time past task.horizon_s
}

TEST_CASE("a torque input is in N m, a force input in kN", "[fmu_model]") {
  const std::vector<std::string> shorter = {"task.horizon_s=0.6", "task.accel_end_s=0.2", "task.brake_end_s=0.4",
                                            "windows.mid_start_s=0.2", "windows.mid_end_s=0.3",
                                            "windows.steady_start_s=0.45", "learning.window_start_s=0.1",
                                            "learning.window_end_s=0.55"};
  const std::string path = testing::SourcePath("configs/examples/two_stage_learning.yaml");
  Config c = LoadConfig(path, shorter);
  FmuModel m(ToYaml(c), path);
  const unsigned motor = Vr(m, "motor.T_N_m"), loa2 = Vr(m, "loa2.u_kN"), dte2 = Vr(m, "stage2.dte_um");
  m.Initialize(0.0);
  const long n = 6000;
  TrialInput in;  // the same inputs in the held input's kilo-units: loa1, then loa2, motor, aux2
  in.u_kN.assign(n + 1, 0.0);
  in.more_inputs.assign(3, std::vector<double>(n + 1, 0.0));
  for (long k = 1000; k <= n; ++k) in.more_inputs[1][static_cast<std::size_t>(k)] = 0.010;  // 10 N m
  for (long k = 3000; k <= n; ++k) in.more_inputs[0][static_cast<std::size_t>(k)] = 0.1;    // 0.1 kN
  const TrialResult ref = SimulateTrial(*MakeSystem(c), c.sampling, c.numerics, in);
  double worst = 0;
  for (long k = 0; k < n; k += 10) {
    m.Set(motor, k >= 1000 ? 10.0 : 0.0);
    m.Set(loa2, k >= 3000 ? 0.1 : 0.0);
    m.DoStep(k * 1e-4, 1e-3);
    worst = std::max(worst, std::fabs(m.Get(dte2) - 1e6 * ref.trace.meshes[1].x_rel_m[static_cast<std::size_t>(k + 10)]));
  }
  CHECK(worst < 1e-3);  // um; the torque's effect on stage2 is ~1 um here, N m taken as kN m: 1000 times it
}

TEST_CASE("an actuator model or a feedback law is refused, not ignored", "[fmu_model]") {
  for (const char* cfg : {"configs/examples/actuator.yaml", "configs/examples/feedback_pd.yaml"}) {
    INFO(cfg);
    const Config c = LoadConfig(testing::SourcePath(cfg));
    REQUIRE(FmuRefusal(c));
    CHECK_THROWS_AS(FmuModel(ToYaml(c), cfg), ConfigError);
  }
  CHECK(!FmuRefusal(testing::Nominal()));
}
