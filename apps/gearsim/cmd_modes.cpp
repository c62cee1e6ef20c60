// gearsim modes CONFIG [--out DIR]: natural frequencies, damping ratios, mode shapes and
// strain energies of the drivetrain linearised at each mesh's mean stiffness, contact closed

#include "common.hpp"
#include "gearilc/experiments/modes.hpp"
#include "gearilc/io/output_stage.hpp"

namespace gearsim {

namespace {

struct ModesCmdOptions {
  ConfigArgs config;
  std::string out;  // empty: the table only
  bool force = false;
};

void Modes(const ModesCmdOptions& opt) {
  using namespace gearilc;
  const Config cfg = LoadOrFail(opt.config);
  std::unique_ptr<io::OutputStage> stage;
  if (!opt.out.empty()) stage = std::make_unique<io::OutputStage>(opt.out, "modes", io::OutputStage::Mode::kReplace, opt.force);
  const ModesResult res = RunModes(cfg);
  std::printf("gearsim modes %s%s\n", ConfigLabel(opt.config).c_str(), opt.out.empty() ? "" : (" -> " + opt.out).c_str());
  std::printf("%4s %12s %8s  %s\n", "mode", "f_Hz", "zeta", "strain energy (largest shares)");
  for (std::size_t i = 0; i < res.modes.size(); ++i) {
    const auto& m = res.modes[i];
    auto shares = m.strain_energy;
    std::sort(shares.begin(), shares.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    std::string text = m.frequency_Hz == 0.0 ? "rigid-body mode" : "";
    for (std::size_t k = 0; k < shares.size() && k < 3 && m.frequency_Hz > 0.0; ++k)
      if (shares[k].second >= 0.01) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s %.0f %%", text.empty() ? "" : ", ", shares[k].first.c_str(),
                      100.0 * shares[k].second);
        text += buf;
      }
    std::printf("%4zu %12.3f %8.4f  %s\n", i + 1, m.frequency_Hz, m.damping_ratio, text.c_str());
  }
  for (const auto& o : res.meshes)
    std::printf("mesh %s: mesh frequency %.4f Hz per task rpm (%.1f .. %.1f Hz over the task's %.0f .. %.0f rpm)\n",
                o.name.c_str(), o.mesh_Hz_per_task_rpm, o.mesh_Hz_per_task_rpm * res.task_min_rpm,
                o.mesh_Hz_per_task_rpm * res.task_max_rpm, res.task_min_rpm, res.task_max_rpm);
  if (stage) {
    stage->WriteText("modes.json", io::ModesSummary(Invoked("modes"), cfg, res).dump(2) + "\n");
    stage->Commit();
  }
}

}  // namespace

void SetupModes(CLI::App& app) {
  auto opt = std::make_shared<ModesCmdOptions>();
  auto* cmd = app.add_subcommand("modes", "Natural frequencies and mode shapes of the linearised drivetrain");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--out", opt->out, "output folder for modes.json (default: the table only)");
  AddForceFlag(cmd, &opt->force);
  cmd->callback([opt]() { Modes(*opt); });
}

}  // namespace gearsim
