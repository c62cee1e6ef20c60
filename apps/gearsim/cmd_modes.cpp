// gearsim modes CONFIG [--out DIR] [--gains]: natural frequencies, damping ratios, mode shapes
// and strain energies of the drivetrain linearised at each mesh's mean stiffness, contact
// closed; with --gains the learning channels' gain matrix H of that linear drivetrain beside
// its finite-difference identification on the nonlinear model

#include "common.hpp"
#include "gearilc/experiments/modes.hpp"
#include "gearilc/experiments/multichannel.hpp"
#include "gearilc/io/output_stage.hpp"

namespace gearsim {

namespace {

struct ModesCmdOptions {
  ConfigArgs config;
  std::string out;  // empty: the table only
  bool force = false;
  bool gains = false;  // the channels' gain matrix, linear and identified
};

// H of the linear drivetrain and by finite differences (a baseline and one trial per channel
// at a tenth of its smaller amplitude bound), side by side; the JSON of both
gearilc::io::Json Gains(const gearilc::Config& cfg) {
  using namespace gearilc;
  if (cfg.drivetrain.empty())
    throw CommandError{kExitBadInput, "modes --gains: needs a drivetrain section (the pair's one channel has G_yu = k_m)"};
  const Drivetrain plant(DrivetrainOf(cfg), cfg.task);
  const auto channels = ResolveChannels(cfg);
  const double f = cfg.channels.gain_frequency_Hz;
  const learner::Matrix H = GainMatrix(plant, channels, f);
  std::vector<double> amplitude;
  for (const auto& c : channels) amplitude.push_back(0.1 * std::min(-c.bounds.u_min, c.bounds.u_max));
  const learner::Matrix fd = IdentifyGains(cfg, amplitude, f);
  std::printf("\ngain matrix H at %g Hz [um per unit]: the linear drivetrain / identified on the nonlinear model "
              "(a trial per channel, input %s on the learning window)\n",
              f, f > 0 ? "a cos(2 pi f t)" : "a constant");
  std::printf("%-14s", "");
  for (std::size_t c = 0; c < channels.size(); ++c) {
    char head[96];
    std::snprintf(head, sizeof head, "%s [%s] a = %g", channels[c].actuator.c_str(), channels[c].unit(), amplitude[c]);
    std::printf(" %28s", head);
  }
  std::printf("\n");
  io::Json meshes = io::Json::array();
  for (std::size_t m = 0; m < H.size(); ++m) {
    std::printf("%-14s", plant.MeshName(static_cast<int>(m)).c_str());
    for (std::size_t c = 0; c < channels.size(); ++c) std::printf(" %13.5g / %-12.5g", H[m][c], fd[m][c]);
    std::printf("\n");
    meshes.push_back(plant.MeshName(static_cast<int>(m)));
  }
  io::Json names = io::Json::array();
  for (const auto& c : channels) names.push_back(io::Json{{"actuator", c.actuator}, {"unit", c.unit()}});
  return io::Json{{"frequency_Hz", f}, {"meshes", meshes}, {"channels", names}, {"amplitude", amplitude},
                  {"H_um_per_unit", H}, {"identified_um_per_unit", fd}};
}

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
    if (!m.kind.empty())
      text = m.kind + (m.multiplicity > 1 ? " (x" + std::to_string(m.multiplicity) + ")" : std::string()) + "; " + text;
    std::printf("%4zu %12.3f %8.4f  %s\n", i + 1, m.frequency_Hz, m.damping_ratio, text.c_str());
  }
  for (const auto& o : res.meshes)
    std::printf("mesh %s: mesh frequency %.4f Hz per task rpm (%.1f .. %.1f Hz over the task's %.0f .. %.0f rpm)\n",
                o.name.c_str(), o.mesh_Hz_per_task_rpm, o.mesh_Hz_per_task_rpm * res.task_min_rpm,
                o.mesh_Hz_per_task_rpm * res.task_max_rpm, res.task_min_rpm, res.task_max_rpm);
  io::Json summary = io::ModesSummary(Invoked("modes"), cfg, res);
  if (opt.gains) summary["gains"] = Gains(cfg);
  if (stage) {
    stage->WriteText("modes.json", summary.dump(2) + "\n");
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
  cmd->add_flag("--gains", opt->gains,
                "also the learning channels' gain matrix H (learning.gain_frequency_Hz): the linear drivetrain's "
                "beside its finite-difference identification on the nonlinear model");
  cmd->callback([opt]() { Modes(*opt); });
}

}  // namespace gearsim
