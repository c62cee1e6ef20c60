// gearsim calibrate CONFIG --targets TARGETS.yaml: fit config keys to target metrics of the
// uncontrolled cases (and measured series) with NLopt, journaled and resumable

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "common.hpp"
#include "gearilc/io/keys.hpp"
#include "gearilc/io/nominal.hpp"
#include "gearilc/integrate/signals.hpp"
#include "gearilc/io/targets.hpp"
#include "gearilc/experiments/ablate.hpp"
#include "gearilc/experiments/batch.hpp"
#include "gearilc/io/batch_folder.hpp"
#include "gearilc/io/calibration_files.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/version.hpp"

namespace gearsim {

namespace {

struct CalibrateCmdOptions {
  ConfigArgs config;
  std::string targets;
  std::string out = "out/calibrate";
  int jobs = 0;
  bool allow_unconverged = false;
  bool force = false;
};

void Calibrate(const CalibrateCmdOptions& opt) {
  using namespace gearilc;
  namespace fs = std::filesystem;
  CalibrationSpec spec;
  try {
    spec = LoadCalibrationSpec(opt.targets);
  } catch (const ConfigError& e) {
    throw CommandError{kExitBadInput, e.what()};
  }
  const Config base = LoadOrFail(opt.config);
  if (opt.config.path == "-")
    throw CommandError{kExitBadInput, "calibrate: the config cannot come from standard input (each evaluation reads it)"};
  std::string text;
  if (!opt.config.path.empty()) {
    std::ifstream in(opt.config.path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  // the config with a fit's assignments over the command line's; the fit sees its problem
  const auto load = [&](const std::vector<std::string>& o) {
    std::vector<std::string> all = opt.config.sets;
    all.insert(all.end(), o.begin(), o.end());
    return opt.config.path.empty() ? LoadNominalConfig(all) : LoadConfigFromString(text, opt.config.path, all);
  };
  const ProblemMaker make = [&](const std::vector<std::string>& o) -> LearningProblem { return load(o); };
  // the start: the config's own values, inside the bounds; the bounds inside the keys' ranges
  // (each refusal at the targets file's line and column)
  std::vector<double> x0;
  try {
    x0 = CalibrationStart(spec, base, make, opt.targets);
  } catch (const ConfigError& e) {
    throw CommandError{kExitBadInput, e.what()};
  }
  // the folder before anything is simulated: ours alone, its journal this fit's (or refused untouched)
  io::OutputStage stage(opt.out, "calibrate", io::OutputStage::Mode::kInPlace, opt.force);
  const std::string journal_path = (fs::path(opt.out) / "evaluations.jsonl").string();
  const std::string key = io::CalibrationKey(ConfigHash(base), spec, kVersion);
  std::optional<io::EvaluationJournal> journal;
  try {
    journal.emplace(journal_path, key);
  } catch (const BatchMismatch& e) {
    if (!opt.force) throw CommandError{kExitBadInput, std::string(e.what()) + " (or --force to start it afresh)"};
    std::fprintf(stderr, "gearsim: --force: %s held another calibration; starting afresh\n", opt.out.c_str());
    stage.Clear();
    journal.emplace(journal_path, key);
  }
  // chaotic targets: a case whose metrics do not converge under tightened tolerances is refused
  {
    std::vector<std::string> cases;
    for (const auto& t : spec.targets)
      if (std::find(cases.begin(), cases.end(), t.case_name) == cases.end()) cases.push_back(t.case_name);
    const LearningProblem start = make(CalibrationOverrides(spec, x0));
    for (const auto& name : cases) {
      LearningProblem c = start;
      for (const auto& a : AblationCases())
        if (a.key == name) a.Apply(&c);
      const TrialOutcome o = RunTrial(c, name, true);
      // a mesh's metric names a mesh of this drivetrain
      for (const auto& t : spec.targets) {
        if (t.case_name != name) continue;
        const bool found = t.is_trace() ? ColumnValues(o.result.trace, t.column).has_value()
                                        : MetricByName(o.metrics, t.metric).has_value();
        if (!found)
          throw CommandError{kExitBadInput, opt.targets + ":" + std::to_string(t.line) + ": " +
                                                (t.is_trace() ? "column '" + t.column : "metric '" + t.metric) +
                                                "' names no mesh of the config's drivetrain"};
      }
      if (o.check && !o.check->all_converged) {
        std::string bad;
        for (const auto& m : o.check->metrics)
          if (!m.converged) bad += (bad.empty() ? "" : ", ") + m.name;
        const std::string msg = "case " + name + " does not converge under --check (" + bad +
                                " change more than check.rel_threshold with the tolerances tightened): its metrics "
                                "are chaotic, a fit to them is not meaningful";
        if (!opt.allow_unconverged) throw CommandError{kExitBadInput, msg + "; --allow-unconverged fits it anyway"};
        std::fprintf(stderr, "gearsim: warning: %s (fitted anyway: --allow-unconverged)\n", msg.c_str());
      }
    }
  }
  io::RemoveCompletionMark(opt.out);  // only now: every refusal above left the folder as it was
  const int jobs = opt.jobs > 0 ? opt.jobs : UsableCores();
  const auto start = std::chrono::steady_clock::now();
  CalibrationResult r;
  try {
    if (journal->loaded() > 0) std::fprintf(stderr, "calibrate: %zu evaluations in the journal, replaying\n", journal->loaded());
    double last = -10.0;
    r = gearilc::Calibrate(make, spec, x0, jobs, &*journal, [&](const CalibrationProgress& p) {
      const bool end = p.evaluations == p.budget;
      if (!end && p.elapsed_s - last < 2.0) return;
      last = p.elapsed_s;
      const long fresh = p.evaluations - p.replayed;
      const double per = fresh > 0 ? p.elapsed_s / static_cast<double>(fresh) : 0.0;
      std::fprintf(stderr, "calibrate: %ld/%ld evaluations (%ld replayed), %s stage, best cost %.4g, %.0f s, ~%.0f s left\n",
                   p.evaluations, p.budget, p.replayed, p.stage, p.best_cost, p.elapsed_s,
                   per * static_cast<double>(std::max(0L, p.budget - p.evaluations)));
    });
  } catch (const BatchMismatch& e) {
    throw CommandError{kExitBadInput, e.what()};
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Config fitted = load(CalibrationOverrides(spec, r.best.x));
  stage.WriteText("calibrated.yaml", io::CalibratedYaml(fitted, spec, r));
  stage.WriteText("summary.json",
                  io::CalibrationSummary(io::SummaryHeader(Invoked("calibrate"), base), spec, r, wall).dump(2) + "\n");
  stage.Commit();

  std::printf("gearsim calibrate %s --targets %s: %ld evaluations (%ld from the journal) in %.1f s -> %s\n",
              ConfigLabel(opt.config).c_str(), opt.targets.c_str(), r.evaluations, r.replayed, wall, opt.out.c_str());
  std::printf("cost (sum of squared weighted residuals): %.6g at the start, %.6g fitted\n", r.initial.cost, r.best.cost);
  std::printf("%-40s %14s %14s %12s %s\n", "parameter", "start", "fitted", "std", "");
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    char sd[32] = "unknown";
    if (std::isfinite(r.std[i])) std::snprintf(sd, sizeof sd, "%.4g", r.std[i]);
    std::printf("%-40s %14.6g %14.6g %12s %s\n", spec.parameters[i].key.c_str(), r.initial.x[i], r.best.x[i], sd,
                r.at_bound[i] ? "at a bound" : "");
  }
  // the target column as wide as its longest entry: a value is never cut ("19.3" for 19.39)
  int tw = 6;
  for (const auto& t : spec.targets) tw = std::max<int>(tw, static_cast<int>(t.Describe().size()));
  std::printf("%-*s %12s %12s %12s\n", tw, "target", "start", "fitted", "residual");
  for (std::size_t i = 0; i < spec.targets.size(); ++i) {
    if (r.best.failed) break;
    std::printf("%-*s %12.6g %12.6g %+12.4g\n", tw, spec.targets[i].Describe().c_str(),
                r.initial.failed ? NAN : r.initial.simulated[i], r.best.simulated[i], r.best.residuals[i]);
  }
  std::printf("residual: sqrt(weight) (simulated - target) / |target| (relative), or the relative RMS difference "
              "of a series\n");
  for (const auto& w : r.warnings) std::printf("warning: %s\n", w.c_str());
  if (r.best.failed) throw CommandError{kExitSolver, "every evaluation failed: " + r.best.failure};
  if (!std::isfinite(r.best.cost))
    throw CommandError{kExitSolver, "the fitted cost is not finite (" + std::to_string(r.best.cost) +
                                        "): a target's scale or a simulated metric overflowed; see summary.json"};
}

}  // namespace

void SetupCalibrate(CLI::App& app) {
  auto opt = std::make_shared<CalibrateCmdOptions>();
  auto* cmd = app.add_subcommand("calibrate", "Fit config keys to target metrics of the uncontrolled cases (NLopt)");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--targets", opt->targets, "the targets file: parameters (key, min, max, scale) and targets")
      ->required();
  cmd->add_option("--out", opt->out, "output folder (re-running into it resumes from its journal)")->capture_default_str();
  cmd->add_option("--jobs,-j", opt->jobs, "threads for the cases of one evaluation, at most 1024 (0 or omitted: the usable cores)")
      ->check(CLI::Range(0, 1024));
  AddForceFlag(cmd, &opt->force);
  cmd->add_flag("--allow-unconverged", opt->allow_unconverged, "fit targets on cases that --check marks unconverged");
  cmd->callback([opt]() { Calibrate(*opt); });
}

}  // namespace gearsim
