// Cost of one uncontrolled nominal 2-s trial by integrator, method and tolerance, the cost of
// one CF-ILC learning update (filtering, windowing, projections) beside it, and the example
// drivetrains' trials against the paper's pair (the drivetrain issue's target: a two-stage
// trial at most 2.5x the single-mesh one on the same horizon and grid).
// Prints a table: median wall time over repeats (one thread), steps, right-hand-side
// evaluations, and the DTE AC RMS so accuracy can be read beside cost.
//   build/release/bench_trial [configs/nominal.yaml] [repeats]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/experiments/learning.hpp"

using namespace gearilc;

namespace {

struct Row {
  std::string label;
  Numerics numerics;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "configs/nominal.yaml";
  const int repeats = argc > 2 ? std::max(1, std::stoi(argv[2])) : 7;
  const Config cfg = LoadConfig(path);
  const Plant plant = MakePlant(cfg);

  std::vector<Row> rows;
  for (auto method : {CvodeMethod::kAdams, CvodeMethod::kBdf}) {
    for (double f : {10.0, 1.0, 0.1, 0.01}) {
      Numerics n = cfg.numerics.Tightened(f);
      n.integrator = IntegratorKind::kCvode;
      n.method = method;
      char label[96];
      std::snprintf(label, sizeof label, "cvode %s rtol %.0e%s", method == CvodeMethod::kAdams ? "adams" : "bdf",
                    n.rtol, f == 1.0 && method == cfg.numerics.method ? " (default)" : "");
      rows.push_back({label, n});
    }
  }
  Numerics rk = cfg.numerics;
  rk.integrator = IntegratorKind::kRk4;
  rows.push_back({"rk4 h 1e-06 s", rk});

  std::printf("uncontrolled nominal trial (%s), median of %d runs, one thread\n", path.c_str(), repeats);
  std::printf("%-32s %10s %9s %10s %8s %12s\n", "integrator", "wall_ms", "steps", "rhs_evals", "events",
              "DTE_AC_um");
  for (const auto& row : rows) {
    std::vector<double> wall;
    TrialResult last;
    const int reps = row.numerics.integrator == IntegratorKind::kRk4 ? std::max(1, repeats / 3) : repeats;
    for (int i = 0; i < reps; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      last = SimulateTrial(plant, cfg.sampling, row.numerics);
      wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    const auto m = ComputeMetrics(last, cfg.windows, cfg.sampling);
    std::printf("%-32s %10.2f %9ld %10ld %8ld %12.6f\n", row.label.c_str(), Median(wall), last.stats.steps,
                last.stats.rhs_evals, last.stats.root_returns, m.dte_ac_rms_um);
  }

  // one learning update against one trial: the update runs between trials
  const auto n = static_cast<std::size_t>(std::lround(cfg.task.horizon_s * cfg.sampling.rate_Hz)) + 1;
  std::vector<double> setup_ms, update_ms, quality_ms, trial_ms;
  const TrialResult base = SimulateTrial(plant, cfg.sampling, cfg.numerics);
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k) y[k] = (base.trace.x_rel_m[k] - plant.derived().x_bias_m) * 1e6;
  const auto m0 = ComputeMetrics(base, cfg.windows, cfg.sampling);
  for (int i = 0; i < repeats; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    learner::Supervisor sup(learner::UpdateOperators(cfg.learning, n, cfg.sampling.rate_Hz,
                                                     plant.derived().G_yu_kN_per_um));
    auto t1 = std::chrono::steady_clock::now();
    sup.Start(y, MeasuresOf(m0));
    const std::vector<double> u = sup.Propose();
    auto t2 = std::chrono::steady_clock::now();
    learner::Scores sc;
    learner::InputQuality(u, sup.operators().lowpass, 10000, cfg.sampling.rate_Hz, &sc);
    auto t3 = std::chrono::steady_clock::now();
    TrialInput in;
    in.u_kN = u;
    SimulateTrial(plant, cfg.sampling, cfg.numerics, in);
    auto t4 = std::chrono::steady_clock::now();
    auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    setup_ms.push_back(ms(t0, t1));
    update_ms.push_back(ms(t1, t2));
    quality_ms.push_back(ms(t2, t3));
    trial_ms.push_back(ms(t3, t4));
  }
  std::printf("\nCF-ILC update vs one trial (%zu samples), median of %d runs\n", n, repeats);
  std::printf("%-52s %10s\n", "step", "wall_ms");
  std::printf("%-52s %10.3f\n", "learner setup (window, FFT plan), once per run", Median(setup_ms));
  std::printf("%-52s %10.3f\n", "update: Eq. 19-20 + Algorithm 1 lines 3-4", Median(update_ms));
  std::printf("%-52s %10.3f\n", "input quality for selection (u_HF, jerk)", Median(quality_ms));
  std::printf("%-52s %10.3f\n", "trial with that input (CVODE, default tolerances)", Median(trial_ms));

  // the drivetrains, interleaved with the pair so a busy machine slows all alike
  const std::string dir = path.substr(0, path.rfind('/') + 1);
  const std::vector<std::string> trains = {path, dir + "examples/drivetrain_nominal.yaml",
                                           dir + "examples/two_stage.yaml", dir + "examples/lateral_torsional.yaml"};
  std::vector<Config> cfgs;
  std::vector<std::unique_ptr<const HybridSystem>> systems;
  for (const auto& t : trains) {
    cfgs.push_back(LoadConfig(t));
    systems.push_back(MakeSystem(cfgs.back()));
  }
  std::vector<std::vector<double>> wall(trains.size());
  std::vector<TrialResult> last(trains.size());
  for (int i = 0; i < repeats; ++i)
    for (std::size_t j = 0; j < trains.size(); ++j) {
      const auto t0 = std::chrono::steady_clock::now();
      last[j] = SimulateTrial(*systems[j], cfgs[j].sampling, cfgs[j].numerics);
      wall[j].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  std::printf("\ndrivetrain trials against the pair's (uncontrolled, 2 s, 10 kHz grid), median of %d interleaved runs\n",
              repeats);
  std::printf("%-44s %6s %10s %9s %10s %8s %9s\n", "config", "states", "wall_ms", "steps", "rhs_evals", "events",
              "x_pair");
  const double pair = Median(wall[0]);
  for (std::size_t j = 0; j < trains.size(); ++j)
    std::printf("%-44s %6zu %10.2f %9ld %10ld %8ld %9.2f\n", trains[j].c_str(), systems[j]->size(), Median(wall[j]),
                last[j].stats.steps, last[j].stats.rhs_evals, last[j].stats.root_returns, Median(wall[j]) / pair);
  return 0;
}
