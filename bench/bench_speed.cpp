// CPU cost of the units that batches, sweeps and fits multiply: one uncontrolled trial,
// one learning run, one perturbation case, one compare, one low-pass call, and a learning
// run against its horizon. Prints `key value` lines (CPU ms: median over repeats, this
// process's CPU clock, one thread) and the figures each unit produced (%.17g), so that
// bench/speed.py can put two builds side by side and say whether their numbers agree.
//   build/release/bench_speed [configs/nominal.yaml] [repeats] [horizons, e.g. 2,4,8,16]

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/compare.hpp"
#include "gearilc/experiments/learning.hpp"
#include "gearilc/experiments/perturb.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/learner/lowpass.hpp"

using namespace gearilc;

namespace {

double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// median CPU ms of fn over repeats
double Time(int repeats, const std::function<void()>& fn) {
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const double t0 = CpuMs();
    fn();
    ms.push_back(CpuMs() - t0);
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void Figure(const char* key, double v) { std::printf("figure %s %.17g\n", key, v); }

void LearningFigures(const std::string& prefix, const LearningRun& run) {
  const int sel = run.selection.tradeoff;
  Figure((prefix + ".tradeoff_trial").c_str(), sel);
  Figure((prefix + ".tradeoff_dte_ac_rms_um").c_str(), run.MetricsOf(sel).dte_ac_rms_um);
  Figure((prefix + ".tradeoff_mesh_force_ac_rms_kN").c_str(), run.MetricsOf(sel).mesh_force_ac_rms_kN);
  Figure((prefix + ".rejected").c_str(), static_cast<double>(run.rejected.size()));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "configs/nominal.yaml";
  const int repeats = argc > 2 ? std::max(1, std::stoi(argv[2])) : 5;
  std::vector<double> horizons;
  {
    std::stringstream ss(argc > 3 ? argv[3] : "2,4,8,16");
    for (std::string h; std::getline(ss, h, ',');) horizons.push_back(std::stod(h));
  }
  const Config cfg = LoadConfig(path);
  const Plant plant = MakePlant(cfg);

  // one uncontrolled trial
  TrialResult base;
  std::printf("trial_cpu_ms %.3f\n", Time(repeats, [&] { base = SimulateTrial(plant, cfg.sampling, cfg.numerics); }));
  const auto m = ComputeMetrics(base, cfg.windows, cfg.sampling);
  std::printf("trial_steps %ld\n", base.stats.steps);
  for (const auto& [key, v] : MetricValues(m)) Figure((std::string("trial.") + key).c_str(), v);

  // one low-pass call on the record
  const std::size_t n = base.trace.x_rel_m.size();
  const learner::LowPass lp(n, cfg.sampling.rate_Hz, cfg.learning.cutoff_Hz);
  std::vector<double> y(n), low;
  for (std::size_t k = 0; k < n; ++k) y[k] = base.trace.x_rel_m[k] * 1e6;
  std::printf("lowpass_cpu_ms %.4f\n", Time(5 * repeats, [&] { low = lp.Apply(y); }));

  // one learning run (the baseline and learning.trials trials)
  LearningRun run;
  std::printf("learning_cpu_ms %.3f\n", Time(std::max(1, repeats / 2), [&] { run = RunLearning(cfg); }));
  LearningFigures("learning", run);

  // one perturbation case (its own baseline, learning and no-rollback re-run)
  CaseRecord rec;
  std::printf("perturb_case_cpu_ms %.3f\n", Time(std::max(1, repeats / 2), [&] { rec = RunCase(cfg, cfg.perturb, 1, 0); }));
  Figure("perturb_case.dte_suppression_pct", rec.dte_suppression_pct);
  Figure("perturb_case.force_suppression_pct", rec.force_suppression_pct);

  // compare: no control, two PIDs, the learning run
  CompareResult cmp;
  std::printf("compare_cpu_ms %.3f\n", Time(1, [&] { cmp = RunCompare(cfg, cfg.compare); }));
  for (const auto& c : cmp.rows) {
    Figure(("compare." + c.key + ".dte_ac_rms_um").c_str(), c.trial.metrics.dte_ac_rms_um);
    Figure(("compare." + c.key + ".mesh_force_ac_rms_kN").c_str(), c.trial.metrics.mesh_force_ac_rms_kN);
  }

  // a learning run against its horizon (the windows stay, the steady tail grows)
  for (double h : horizons) {
    Config c = cfg;
    c.task.horizon_s = h;
    Validate(c);
    LearningRun r;
    std::printf("horizon_%g_learning_cpu_ms %.3f\n", h, Time(1, [&] { r = RunLearning(c); }));
    LearningFigures("horizon_" + std::to_string(static_cast<int>(h)), r);
  }
  return 0;
}
