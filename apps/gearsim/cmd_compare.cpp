// gearsim compare CONFIG: no control, traditional PID, incremental PID and CF-ILC (section 3.5)

#include "common.hpp"
#include "gearilc/experiments/compare.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/io/reference.hpp"
#include "gearilc/io/trace_csv.hpp"
#include "gearilc/io/trace_h5.hpp"

namespace gearsim {

namespace {

struct CompareCmdOptions {
  ConfigArgs config;
  std::string out = "out/compare";
  bool force = false;
};

void Compare(const CompareCmdOptions& opt) {
  using namespace gearilc;
  const Config cfg = LoadOrFail(opt.config);
  RefuseVariation(cfg, "compare");
  io::OutputStage stage(opt.out, "compare", io::OutputStage::Mode::kReplace, opt.force);  // checked before simulating
  const CompareResult res = RunCompare(cfg, cfg.compare);

  const io::Json summary = io::CompareSummary(Invoked("compare"), cfg, res);

  std::vector<io::NamedTrial> traces;
  for (const auto& r : res.rows) traces.push_back({r.key, &r.trial.result, r.label});
  if (cfg.output.format == TraceFormat::kH5) {
    io::WriteTraceH5(stage.Path("trace.h5"), traces, {}, nullptr, cfg);
  } else {
    for (const auto& t : traces) io::WriteTraceCsv(stage.Path(t.group + ".csv"), *t.trial);
  }
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.Commit();

  std::printf("gearsim compare %s -> %s\n", ConfigLabel(opt.config).c_str(), opt.out.c_str());
  std::printf("%-30s %9s %9s %8s %8s %7s %5s %12s %10s\n", "controller", "DTE_um", "F_kN", "S_DTE%", "S_F%",
              "loss%", "reeng", "peak/bound", "dw_max");
  for (const auto& r : res.rows) {
    const auto& m = r.trial.metrics;
    char peak[32] = "-";
    if (r.key != "no_control") std::snprintf(peak, sizeof peak, "%.3f (%s)", r.peak_ratio, r.key == "cf_ilc" ? "u" : "a");
    std::printf("%-30s %9.4f %9.4f %8.2f %8.2f %7.3f %5ld %12s %10.4f\n", r.label.c_str(), m.dte_ac_rms_um,
                m.mesh_force_ac_rms_kN, r.dte_suppression_pct, r.force_suppression_pct, m.contact_loss_pct,
                m.reengagements, peak, r.max_speed_deviation_rad_per_s);
  }
  auto row = [](const char* key) {
    const auto& p = io::PaperTable2(key);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.2f um / %.3f kN / %.2f %% / %.0f", p["dte_ac_rms_um"].get<double>(),
                  p["mesh_force_ac_rms_kN"].get<double>(), p["contact_loss_pct"].get<double>(),
                  p["reengagements"].get<double>());
    return std::string(buf);
  };
  std::printf("paper (Table 2): PID %s; CF-ILC %s\n", row("pid").c_str(), row("cf_ilc").c_str());
}

}  // namespace

void SetupCompare(CLI::App& app) {
  auto opt = std::make_shared<CompareCmdOptions>();
  auto* cmd = app.add_subcommand("compare", "No control, speed-channel PIDs and CF-ILC on the same plant and task");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  AddForceFlag(cmd, &opt->force);
  cmd->callback([opt]() { Compare(*opt); });
}

}  // namespace gearsim
