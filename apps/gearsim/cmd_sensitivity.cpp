// gearsim sensitivity CONFIG --method sobol|morris --param KEY=MIN:MAX[:log] ... --samples N:
// global sensitivity over config keys, the design's rows run as a sweep on the batch engine

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common.hpp"
#include "sweep_batch.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/io/sensitivity_folder.hpp"
#include "gearilc/io/sweep_folder.hpp"

namespace gearsim {

namespace {

struct SensitivityCmdOptions {
  ConfigArgs config;
  std::string method;
  std::vector<std::string> params;  // KEY=MIN:MAX[:log]
  long samples = 0;
  bool second_order = false;
  int levels = 4;
  std::uint64_t seed = 1;
  int resamples = 100;
  double conf_level = 0.95;
  bool learning = false;
  std::string model = "plant";
  int jobs = 0;
  std::string shard = "1/1";
  std::string out = "out/sensitivity";
  bool force = false;
};

// rows loaded before the study starts: a bad value in them is exit 2 at once (row 0 of a
// Sobol' design is every factor at its minimum); a later row that does not load is a failed
// row, its block left out of the indices with the reason in summary.json
constexpr long kRowsChecked = 256;

constexpr double kPi = 3.141592653589793;
// the Ishigami model's factors (Ishigami and Homma 1990: a = 7, b = 0.1 on [-pi, pi]^3)
const char* const kIshigamiKeys[3] = {"x1", "x2", "x3"};

gearilc::SensitivityParam Param(const std::string& text, bool ishigami) {
  const std::string flag = "--param";
  gearilc::SensitivityParam p;
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) Bad(flag, text, "expected KEY=MIN:MAX or KEY=MIN:MAX:log");
  if (ishigami) {
    p.key = text.substr(0, eq);
    if (p.key != "x1" && p.key != "x2" && p.key != "x3") Bad(flag, text, "the Ishigami model's factors are x1, x2, x3");
  } else {
    const gearilc::SweepAxis a = Axis(flag, text);
    p.key = a.key;
    p.integer = a.integer;
  }
  std::vector<std::string> parts;
  std::stringstream ss(text.substr(eq + 1));
  for (std::string s; std::getline(ss, s, ':');) parts.push_back(s);
  if (parts.size() != 2 && !(parts.size() == 3 && parts[2] == "log"))
    Bad(flag, text, "expected KEY=MIN:MAX or KEY=MIN:MAX:log");
  p.min = Number(flag, text, parts[0]);
  p.max = Number(flag, text, parts[1]);
  p.log = parts.size() == 3;
  return p;
}

gearilc::SensitivityDesign Design(const SensitivityCmdOptions& opt) {
  using namespace gearilc;
  SensitivityDesign d;
  d.method = opt.method == "morris" ? SensitivityMethod::kMorris : SensitivityMethod::kSobol;
  const bool ishigami = opt.model == "ishigami";
  for (const auto& t : opt.params) d.params.push_back(Param(t, ishigami));
  if (ishigami && d.params.empty())
    for (const char* k : kIshigamiKeys) d.params.push_back({k, -kPi, kPi, false, false});
  for (std::size_t i = 0; i < d.params.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (d.params[i].key == d.params[j].key) throw CommandError{kExitBadInput, "--param " + d.params[i].key + ": given twice"};
  d.samples = opt.samples;
  d.second_order = opt.second_order;
  d.levels = opt.levels;
  d.seed = opt.seed;
  d.resamples = opt.resamples;
  d.conf_level = opt.conf_level;
  if (d.method == SensitivityMethod::kMorris && opt.second_order)
    throw CommandError{kExitBadInput, "--second-order: a Sobol' option (Morris has no second-order indices)"};
  if (const std::string why = d.Problem(); !why.empty()) throw CommandError{kExitBadInput, "sensitivity: " + why};
  if (d.method == SensitivityMethod::kSobol && (d.samples & (d.samples - 1)) != 0)
    std::fprintf(stderr, "gearsim: warning: --samples %ld is not a power of 2; a Sobol' design is balanced at powers of 2\n",
                 d.samples);
  return d;
}

// the headline outputs' indices on stdout (all of them are in indices.csv)
void PrintIndices(const gearilc::SensitivityDesign& d, const std::vector<gearilc::OutputIndices>& all,
                  const std::vector<std::string>& headline) {
  const bool sobol = d.method == gearilc::SensitivityMethod::kSobol;
  std::size_t w = 8;
  for (const auto& p : d.params) w = std::max(w, p.key.size());
  for (const auto& name : headline)
    for (const auto& o : all) {
      if (o.metric != name) continue;
      if (!o.defined) {
        std::printf("%s: no indices: %s\n", o.metric.c_str(), o.reason.c_str());
        continue;
      }
      std::printf("%s (%ld %s)\n", o.metric.c_str(), o.blocks_used, sobol ? "base samples" : "trajectories");
      std::printf("  %-*s %9s %9s %9s %9s\n", static_cast<int>(w), "key", sobol ? "S1" : "mu_star",
                  sobol ? "S1_conf" : "conf", sobol ? "ST" : "sigma", sobol ? "ST_conf" : "mu");
      for (std::size_t j = 0; j < d.params.size(); ++j) {
        if (sobol)
          std::printf("  %-*s %9.4f %9.4f %9.4f %9.4f\n", static_cast<int>(w), d.params[j].key.c_str(), o.sobol.S1[j],
                      o.sobol.S1_conf[j], o.sobol.ST[j], o.sobol.ST_conf[j]);
        else
          std::printf("  %-*s %9.4g %9.4g %9.4g %9.4g\n", static_cast<int>(w), d.params[j].key.c_str(), o.morris.mu_star[j],
                      o.morris.mu_star_conf[j], o.morris.sigma[j], o.morris.mu[j]);
      }
    }
}

// the built-in Ishigami model: evaluated at once, no config and no journal
void RunIshigami(const SensitivityCmdOptions& opt, const gearilc::SensitivityDesign& d) {
  using namespace gearilc;
  if (opt.learning || opt.shard != "1/1" || !opt.config.path.empty() || !opt.config.sets.empty())
    throw CommandError{kExitBadInput, "--model ishigami takes no config, --set, --learning or --shard"};
  std::vector<double> y(static_cast<std::size_t>(d.Rows()));
  std::string csv = "sample";
  for (const auto& p : d.params) csv += "," + p.key;
  csv += ",y\n";
  char buf[40];
  for (long r = 0; r < d.Rows(); ++r) {
    const auto x = d.Row(r);
    double v[3] = {0.0, 0.0, 0.0};  // a factor left out stays at 0
    for (std::size_t c = 0; c < x.size(); ++c) v[d.params[c].key[1] - '1'] = x[c];
    y[static_cast<std::size_t>(r)] = Ishigami(v[0], v[1], v[2]);
    csv += std::to_string(r);
    for (double xi : x) {
      std::snprintf(buf, sizeof buf, ",%.17g", xi);
      csv += buf;
    }
    std::snprintf(buf, sizeof buf, ",%.17g\n", y[static_cast<std::size_t>(r)]);
    csv += buf;
  }
  const std::vector<OutputIndices> indices = {Analyze(d, "y", y, std::vector<bool>(y.size(), false))};
  io::OutputStage stage(opt.out, "sensitivity", io::OutputStage::Mode::kReplace, opt.force);
  // the model stands in for a config: its source names it, its hash covers its constants
  const std::string model = "built-in Ishigami model (a = 7, b = 0.1)";
  io::Json summary = io::SummaryHeader(Invoked("sensitivity"), model, Fnv1a(model), {});
  summary["model"] = "ishigami";
  summary["sensitivity"] = io::SensitivityJson(d, indices);
  stage.WriteText("samples.csv", csv);
  stage.WriteText("indices.csv", io::IndicesCsv(d, indices));
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.Commit();
  PrintIndices(d, indices, {"y"});
  std::printf("gearsim sensitivity (Ishigami, a = 7, b = 0.1): %ld rows -> %s/indices.csv\n", d.Rows(), opt.out.c_str());
}

void Sensitivity(const SensitivityCmdOptions& opt) {
  using namespace gearilc;
  const SensitivityDesign d = Design(opt);
  if (opt.model == "ishigami") return RunIshigami(opt, d);
  SweepSpec spec;
  for (const auto& p : d.params) spec.axes.push_back({p.key, {}, p.integer});
  spec.learning = opt.learning;
  spec.design = d;
  std::vector<long> checks;
  for (long r = 0; r < std::min(d.Rows(), kRowsChecked); ++r) checks.push_back(r);
  SweepBatchOptions bo;
  bo.config = opt.config;
  bo.jobs = opt.jobs;
  bo.shard = opt.shard;
  bo.out = opt.out;
  bo.force = opt.force;
  bo.command = "sensitivity";
  bo.unit = "rows";
  SweepBatch batch = RunSweepBatch(bo, spec, checks);
  const bool whole = batch.shard_count == 1;
  io::Json summary = io::SweepSummary(io::SummaryHeader(Invoked("sensitivity"), batch.base), spec,
                                      whole ? std::string() : opt.shard, batch.points, batch.run.wall_s);
  std::vector<OutputIndices> indices;
  if (whole) {
    indices = AnalyzeSweep(spec, batch.points);
    summary["sensitivity"] = io::SensitivityJson(d, indices);
    batch.stage->WriteText("indices.csv", io::IndicesCsv(d, indices));
  }
  batch.stage->WriteText("samples.csv", io::SamplesCsv(spec, batch.points));
  batch.stage->WriteText("summary.json", summary.dump(2) + "\n");
  batch.stage->Commit();
  if (whole) {
    std::vector<std::string> headline = {"dte_ac_rms_um", "mesh_force_ac_rms_kN", "contact_loss_pct", "reengagements"};
    if (opt.learning) headline.insert(headline.end(), {"dte_suppression_pct", "force_suppression_pct"});
    PrintIndices(d, indices, headline);
    std::printf("gearsim sensitivity %s: %s, %zu factors, %zu rows (%ld resumed) in %.1f s wall with %d jobs -> %s/indices.csv "
                "(%zu outputs)\n",
                ConfigLabel(opt.config).c_str(), SensitivityMethodName(d.method), d.params.size(), batch.points.size(),
                batch.run.resumed, batch.run.wall_s, batch.jobs, opt.out.c_str(), indices.size());
  } else {
    std::printf("gearsim sensitivity %s: shard %s, %zu rows (%ld resumed) in %.1f s wall -> %s; the indices need every "
                "shard: gearsim merge FOLDERS... --out DIR\n",
                ConfigLabel(opt.config).c_str(), opt.shard.c_str(), batch.points.size(), batch.run.resumed,
                batch.run.wall_s, opt.out.c_str());
  }
  ReportFailedPoints(batch.points, "rows", opt.out + "/samples.csv", "; their blocks are left out");
  // a study none of whose outputs has indices did not do its job (the rows are kept)
  const bool any = std::any_of(indices.begin(), indices.end(), [](const OutputIndices& o) { return o.defined; });
  if (whole && !indices.empty() && !any)
    throw CommandError{kExitSolver, "no output has indices (" + indices.front().metric + ": " + indices.front().reason +
                                        "); the rows are in " + opt.out + "/samples.csv"};
}

}  // namespace

void SetupSensitivity(CLI::App& app) {
  auto opt = std::make_shared<SensitivityCmdOptions>();
  auto* cmd = app.add_subcommand("sensitivity", "Global sensitivity (Sobol' or Morris) of every trial figure to config keys");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--method", opt->method, "sobol (Saltelli's design, S1 and ST) | morris (elementary effects)")
      ->required()
      ->check(CLI::IsMember({"sobol", "morris"}));
  cmd->add_option("--param", opt->params, "KEY=MIN:MAX[:log], repeatable: a factor, uniform on its range (or its log)");
  cmd->add_option("--samples", opt->samples, "Sobol': N base samples (N (D + 2) rows); Morris: trajectories (N (D + 1) rows)")
      ->required();
  cmd->add_flag("--second-order", opt->second_order, "Sobol': also S2 (N (2D + 2) rows)");
  cmd->add_option("--levels", opt->levels, "Morris: grid levels p (even)")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Morris trajectories and bootstrap resamples")->capture_default_str();
  cmd->add_option("--resamples", opt->resamples, "bootstrap resamples for the confidence half-widths")->capture_default_str();
  cmd->add_option("--conf-level", opt->conf_level, "their confidence level")->capture_default_str();
  cmd->add_flag("--learning", opt->learning, "per row the CF-ILC learning; its trade-off trial's reductions are outputs too");
  cmd->add_option("--model", opt->model, "plant | ishigami (the built-in test function, factors x1 x2 x3)")
      ->check(CLI::IsMember({"plant", "ishigami"}))
      ->capture_default_str();
  AddBatchFlags(cmd, &opt->jobs, &opt->shard, &opt->out, "rows with row % n == i - 1; gearsim merge joins them");
  AddForceFlag(cmd, &opt->force);
  cmd->callback([opt]() { Sensitivity(*opt); });
}

}  // namespace gearsim
