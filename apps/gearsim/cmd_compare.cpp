// gearsim compare CONFIG: no control, traditional PID, incremental PID and CF-ILC (section 3.5)

#include "common.hpp"
#include "gearilc/experiments/compare.hpp"
#include "gearilc/io/io.hpp"

namespace gearsim {

namespace {

struct CompareCmdOptions {
  ConfigArgs config;
  std::string out = "out/compare";
};

void Compare(const CompareCmdOptions& opt) {
  using namespace gearilc;
  const Config cfg = LoadOrFail(opt.config);
  const CompareResult res = RunCompare(cfg);

  io::Json summary = io::SummaryHeader(cfg, "compare");
  summary["accel_bound_rad_per_s2"] = cfg.compare.accel_bound_rad_per_s2;
  summary["force_bound_kN"] = std::max(cfg.learning.u_max_kN, -cfg.learning.u_min_kN);
  io::Json rows;
  for (const auto& r : res.rows) {
    io::Json j = io::TrialJson(r.trial);
    j["label"] = r.label;
    j["dte_suppression_pct"] = r.dte_suppression_pct;
    j["force_suppression_pct"] = r.force_suppression_pct;
    if (r.key == "pid" || r.key == "incremental_pid") j["peak_accel_over_bound"] = r.peak_ratio;
    if (r.key == "cf_ilc") {
      j["peak_force_over_bound"] = r.peak_ratio;
      j["trial"] = res.learning.selection.tradeoff;
    }
    j["max_speed_deviation_rad_per_s"] = r.max_speed_deviation_rad_per_s;
    rows[r.key] = j;
  }
  summary["controllers"] = rows;

  std::vector<io::NamedTrial> traces;
  for (const auto& r : res.rows) traces.push_back({r.key, &r.trial.result});
  io::OutputStage stage(opt.out);
  if (cfg.output.format == TraceFormat::kH5) {
    io::WriteTraceH5(stage.Path("trace.h5"), traces, {}, cfg);
  } else {
    for (const auto& t : traces) io::WriteTraceCsv(stage.Path(t.group + ".csv"), *t.trial);
  }
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.Commit();

  std::printf("gearsim compare %s -> %s\n", opt.config.path.c_str(), opt.out.c_str());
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
  std::printf("paper (Table 2): PID 19.39 um / 1.431 kN / 3.15 %% / 28; CF-ILC 17.54 / 1.100 / 0.55 %% / 5\n");
}

}  // namespace

void SetupCompare(CLI::App& app) {
  auto opt = std::make_shared<CompareCmdOptions>();
  auto* cmd = app.add_subcommand("compare", "No control, speed-channel PIDs and CF-ILC on the same plant and task");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  cmd->callback([opt]() { Compare(*opt); });
}

}  // namespace gearsim
