// gearsim ablate CONFIG: the full model and the six uncontrolled cases of Table 2

#include <cmath>
#include <sstream>

#include "common.hpp"
#include "gearilc/io/io.hpp"

namespace gearsim {

namespace {

struct AblateOptions {
  ConfigArgs config;
  std::string out = "out/ablate";
  bool check = false;
};

// the markdown table: ours beside the paper's Table 2 and the conventions page's figures
std::string MarkdownTable(const std::vector<gearilc::TrialOutcome>& rows) {
  const auto& cases = gearilc::AblationCases();
  std::ostringstream md;
  md << "# Table 2: uncontrolled ablation cases\n\n"
     << "Window 0.40-0.60 s. `paper` is Table 2 of the paper; `reference` is the conventions "
        "page's independent implementation (DTE / F / loss / re-engagements).\n\n"
     << "| case | DTE AC RMS um (paper) | F_mesh AC RMS kN (paper) | contact loss % (paper) | "
        "re-engagements (paper) | reference | converged |\n"
     << "|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& m = rows[i].metrics;
    const auto& c = cases[i];
    std::string conv = "not checked";
    if (rows[i].check) conv = rows[i].check->all_converged ? "yes" : "**no** (vibro-impact: regime only)";
    std::snprintf(buf, sizeof buf, "| %s | %.2f (%.2f) | %.3f (%.3f) | %.2f (%.2f) | %ld (%.0f) | %s | %s |\n",
                  c.label.c_str(), m.dte_ac_rms_um, c.paper[0], m.mesh_force_ac_rms_kN, c.paper[1],
                  m.contact_loss_pct, c.paper[2], m.reengagements, c.paper[3], c.reference.c_str(),
                  conv.c_str());
    md << buf;
  }
  md << "\nRows marked vibro-impact (no contact damping, combined removal) are sensitive to the "
        "integrator: only their regime is meaningful. Run with `--check` to see it.\n";
  return md.str();
}

void Ablate(const AblateOptions& opt) {
  using namespace gearilc;
  const Config cfg = LoadOrFail(opt.config);
  const auto rows = RunAblation(cfg, opt.check);
  io::Json summary = io::SummaryHeader(cfg, "ablate");
  io::Json cases;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    io::Json j = io::TrialJson(rows[i]);
    const auto& c = AblationCases()[i];
    j["label"] = c.label;
    j["vibro_impact"] = c.vibro_impact;
    j["paper"] = io::Json{{"dte_ac_rms_um", c.paper[0]}, {"mesh_force_ac_rms_kN", c.paper[1]},
                          {"contact_loss_pct", c.paper[2]}, {"reengagements", c.paper[3]}};
    cases[c.key] = j;
  }
  summary["cases"] = cases;
  io::OutputStage stage(opt.out);
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.WriteText("table2.md", MarkdownTable(rows));
  stage.Commit();

  std::printf("gearsim ablate %s -> %s\n", opt.config.path.c_str(), opt.out.c_str());
  std::vector<const TrialOutcome*> ptrs;
  for (const auto& r : rows) ptrs.push_back(&r);
  PrintMetricsTable(ptrs);
}

}  // namespace

void SetupAblate(CLI::App& app) {
  auto opt = std::make_shared<AblateOptions>();
  auto* cmd = app.add_subcommand("ablate", "Run the full model and the six uncontrolled ablations of Table 2");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  cmd->add_flag("--check", opt->check, "repeat each case with tolerances tightened and flag unconverged metrics");
  cmd->callback([opt]() { Ablate(*opt); });
}

}  // namespace gearsim
