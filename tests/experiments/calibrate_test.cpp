// calibrate's pieces: metric names, the residuals of an evaluation against its definition,
// and a one-parameter fit of a monotone target, with its std and the identifiability flag.

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "gearilc/experiments/calibrate.hpp"
#include "gearilc/experiments/trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {
ProblemMaker Maker() {
  return [](const std::vector<std::string>& o) { return LoadConfig(testing::SourcePath("configs/nominal.yaml"), o); };
}

class MemoryStore : public EvaluationStore {
 public:
  std::optional<Evaluation> Find(const std::vector<double>& x) override {
    auto it = m.find(x);
    if (it == m.end()) return std::nullopt;
    return it->second;
  }
  void Save(const Evaluation& e) override { m[e.x] = e; }
  std::map<std::vector<double>, Evaluation> m;
};
}  // namespace

TEST_CASE("every metric name reads its field", "[calibrate]") {
  TrialMetrics m;
  m.dte_ac_rms_um = 1;
  m.reengagements = 7;
  m.force_order_kN = {0, 0.5, 0};
  CHECK(*MetricByName(m, "dte_ac_rms_um") == 1);
  CHECK(*MetricByName(m, "reengagements") == 7);
  CHECK(*MetricByName(m, "force_order_2_kN") == 0.5);
  CHECK_FALSE(MetricByName(m, "no_such"));
  for (const auto& n : MetricNames()) CHECK(MetricByName(m, n));
}

TEST_CASE("an evaluation's residuals are sqrt(w) (simulated - value) / |value|", "[calibrate]") {
  CalibrationSpec s;
  s.parameters = {{"contact.damping_N_s_per_m", 1000, 10000, false}};
  CalibrationTarget t;
  t.metric = "dte_ac_rms_um";
  t.value = 10.0;
  t.weight = 4.0;
  CalibrationTarget a = t;
  a.case_name = "no_tvms";
  a.metric = "mesh_force_ac_rms_kN";
  a.value = 2.0;
  a.relative = false;
  a.weight = 1.0;
  s.targets = {t, a};
  const Evaluation e = Evaluate(Maker(), s, {4783}, 2);
  const auto full = RunTrial(testing::Nominal(), "full", false).metrics;
  Config nt = testing::Nominal();
  nt.terms.tvms = false;
  const auto no_tvms = RunTrial(nt, "no_tvms", false).metrics;
  CHECK(e.simulated[0] == full.dte_ac_rms_um);
  CHECK(e.residuals[0] == Approx(2.0 * (full.dte_ac_rms_um - 10.0) / 10.0));
  CHECK(e.residuals[1] == Approx(no_tvms.mesh_force_ac_rms_kN - 2.0));
  CHECK(e.cost == Approx(e.residuals[0] * e.residuals[0] + e.residuals[1] * e.residuals[1]));
  CHECK(CalibrationOverrides(s, {4783.5}) == std::vector<std::string>{"contact.damping_N_s_per_m=4783.5"});
}

TEST_CASE("a one-parameter fit finds the damping behind a target and flags a parameter no target sees", "[calibrate]") {
  Config truth = testing::Nominal();
  truth.gear.contact_damping_N_s_per_m = 6000;
  const double target = RunTrial(truth, "t", false).metrics.mesh_force_ac_rms_kN;
  CalibrationSpec s;
  // the separated-state damping has no effect on the force (Eq. 14): nothing can fix it
  s.parameters = {{"contact.damping_N_s_per_m", 3000, 9000, true}, {"contact.separated_damping_N_s_per_m", 0, 100, false}};
  CalibrationTarget t;
  t.metric = "mesh_force_ac_rms_kN";
  t.value = target;
  s.targets = {t};
  s.global_evaluations = 12;
  s.local_evaluations = 40;
  MemoryStore store;
  const auto r = Calibrate(Maker(), s, {4783, 0}, 2, &store);
  CHECK(r.best.x[0] == Approx(6000).epsilon(2e-3));
  CHECK(std::isfinite(r.std[0]));
  CHECK_FALSE(std::isfinite(r.std[1]));
  bool flagged = false;
  for (const auto& w : r.warnings) flagged = flagged || w.find("separated_damping_N_s_per_m is not identifiable") != std::string::npos;
  CHECK(flagged);
  CHECK(r.evaluations == 1 + r.global_evaluations + r.local_evaluations + r.jacobian_evaluations);
  // a fresh store replays nothing, even where the optimiser asks for a point twice (a fresh
  // folder said "(2 from the journal)")
  CHECK(r.replayed == 0);
  // the same fit again from the store: every evaluation replayed, the same answer
  const auto again = Calibrate(Maker(), s, {4783, 0}, 1, &store);
  CHECK(again.replayed == again.evaluations);
  CHECK(again.best.x == r.best.x);
  // the first evaluation is x0 itself (not x0 mapped through the log scale and back wrongly)
  CHECK(r.initial.x[0] == Approx(4783).epsilon(1e-12));
  // the covariance scales with the squared tolerance: twice the tolerance, twice the std
  s.target_tolerance *= 2;
  const auto wide = Calibrate(Maker(), s, {4783, 0}, 1, &store);
  CHECK(wide.replayed == wide.evaluations);
  CHECK(wide.std[0] == Approx(2.0 * r.std[0]).epsilon(1e-9));
}

TEST_CASE("a trace target between samples reads the trace linearly interpolated", "[calibrate]") {
  const Config nominal = testing::Nominal();
  const auto tr = RunTrial(nominal, "t", false).result.trace;
  CalibrationSpec s;
  s.parameters = {{"contact.damping_N_s_per_m", 1000, 10000, false}};
  CalibrationTarget t;
  t.column = "dte_um";
  t.trace_file = "measured.csv";
  t.relative = false;
  const double dt = tr.t_s[1] - tr.t_s[0];
  for (std::size_t k = 100; k + 1 < tr.size(); k += 37) {
    t.t_s.push_back(tr.t_s[k] + 0.3 * dt);
    t.y.push_back(1e6 * (tr.x_rel_m[k] + 0.3 * (tr.x_rel_m[k + 1] - tr.x_rel_m[k])));
  }
  s.targets = {t};
  const Evaluation e = Evaluate(Maker(), s, {nominal.gear.contact_damping_N_s_per_m}, 1);
  CHECK(e.simulated[0] < 1e-9);  // the trace, interpolated linearly at the target's times
}
