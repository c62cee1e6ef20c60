// gearsim ablate CONFIG: the full model and the six uncontrolled cases of Table 2

#include "common.hpp"
#include "gearilc/experiments/ablate.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/io/trace_csv.hpp"
#include "gearilc/io/trace_h5.hpp"

namespace gearsim {

namespace {

struct AblateOptions {
  ConfigArgs config;
  std::string out = "out/ablate";
  bool force = false;
  bool check = false;
};

void Ablate(const AblateOptions& opt) {
  using namespace gearilc;
  const Config cfg = LoadOrFail(opt.config);
  io::OutputStage stage(opt.out, "ablate", io::OutputStage::Mode::kReplace, opt.force);  // checked before simulating
  const auto rows = RunAblation(cfg, opt.check);
  // one trace per case, named as in the summary
  std::vector<io::NamedTrial> traces;
  for (const auto& r : rows) traces.push_back({r.name, &r.result, "ablation case " + r.name});
  if (cfg.output.format == TraceFormat::kH5) {
    io::WriteTraceH5(stage.Path("trace.h5"), traces, {}, nullptr, cfg);
  } else {
    for (const auto& t : traces) io::WriteTraceCsv(stage.Path(t.group + ".csv"), *t.trial);
  }
  stage.WriteText("summary.json", io::AblationSummary(Invoked("ablate"), cfg, rows).dump(2) + "\n");
  stage.WriteText("table2.md", io::AblationMarkdown(cfg, rows));
  stage.Commit();

  std::printf("gearsim ablate %s -> %s\n", ConfigLabel(opt.config).c_str(), opt.out.c_str());
  std::vector<const TrialOutcome*> ptrs;
  for (const auto& r : rows) ptrs.push_back(&r);
  PrintMetricsTable(ptrs, "case");
  std::vector<std::pair<std::string, const TrialMetrics*>> per_mesh;
  for (const auto& r : rows) per_mesh.push_back({r.name, &r.metrics});
  PrintMeshTable(per_mesh, "case");
}

}  // namespace

void SetupAblate(CLI::App& app) {
  auto opt = std::make_shared<AblateOptions>();
  auto* cmd = app.add_subcommand("ablate", "Run the full model and the six uncontrolled ablations of Table 2 (on a drivetrain: also on each mesh alone)");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  AddForceFlag(cmd, &opt->force);
  cmd->add_flag("--check", opt->check, "repeat each case with tolerances tightened and flag unconverged metrics");
  cmd->callback([opt]() { Ablate(*opt); });
}

}  // namespace gearsim
