// gearsim run CONFIG: the baseline trial (and, with learning trials configured, CF-ILC)

#include <iostream>

#include "common.hpp"
#include "gearilc/io.hpp"

namespace gearsim {

namespace {

struct RunOptions {
  std::string config;
  std::string out = "out/run";
  std::string format;  // h5 | csv; empty: the config's output.format
  bool check = false;
};

void WriteTrials(gearilc::io::OutputStage& stage, const gearilc::Config& cfg,
                 const std::vector<std::pair<std::string, const gearilc::TrialResult*>>& trials) {
  using namespace gearilc;
  if (cfg.output.format == TraceFormat::kH5) {
    std::vector<io::NamedTrial> named;
    for (const auto& [name, r] : trials) named.push_back({name, r});
    io::WriteTraceH5(stage.Path("trace.h5"), named, {}, cfg);
  } else {
    for (const auto& [name, r] : trials) {
      io::WriteTraceCsv(stage.Path(name + ".csv"), *r);
      io::WriteEventsCsv(stage.Path(name + "_events.csv"), *r);
    }
  }
}

void Run(const RunOptions& opt) {
  using namespace gearilc;
  const Config cfg = LoadOrFail(opt.config, opt.format);
  // simulate everything first: nothing is written unless every trial finished
  TrialOutcome baseline = RunTrial(cfg, "baseline", opt.check);
  io::Json summary = io::SummaryHeader(cfg, "run");
  summary["trials"] = io::Json::array({io::TrialJson(baseline)});

  io::OutputStage stage(opt.out);
  WriteTrials(stage, cfg, {{"baseline", &baseline.result}});
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.Commit();

  std::printf("gearsim run %s -> %s\n", opt.config.c_str(), opt.out.c_str());
  PrintMetricsTable({&baseline});
  const auto& s = baseline.result.stats;
  std::printf("solver: %ld steps, %ld rhs evals, %ld events, %.3f s wall\n", s.steps, s.rhs_evals,
              s.root_returns, s.wall_s);
}

}  // namespace

void SetupRun(CLI::App& app, int* /*exit_code*/) {
  auto opt = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Simulate the baseline trial (and the CF-ILC learning trials)");
  cmd->add_option("config", opt->config, "YAML config file")->required();
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  cmd->add_option("--format", opt->format, "trace format (default: the config's output.format)")
      ->check(CLI::IsMember({"h5", "csv"}));
  cmd->add_flag("--check", opt->check, "repeat each trial with tolerances tightened and flag unconverged metrics");
  cmd->callback([opt]() { Run(*opt); });
}

}  // namespace gearsim
