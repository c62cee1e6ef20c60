// gearsim fmu CONFIG --out plant.fmu: the config's plant as an FMI 2.0 co-simulation FMU, with
// gearsim's own integrator and event location inside doStep (io/fmu_archive.hpp)

#include "common.hpp"
#include "fmu_library.hpp"
#include "gearilc/io/fmu_archive.hpp"
#include "gearilc/io/fmu_model.hpp"
#include "gearilc/io/output_stage.hpp"

namespace gearsim {

namespace {

struct FmuCmdOptions {
  ConfigArgs config;
  std::string out;
  bool force = false;
};

void Fmu(const FmuCmdOptions& opt) {
  using namespace gearilc;
  const std::string library = FmuLibrary();
  if (library.empty())
    throw CommandError{kExitRuntime, "fmu: this gearsim was built without the FMI 2.0 headers (python3 -m pip install "
                                     "fmpy, then configure and build again: CMake takes them from fmpy)"};
  const Config cfg = LoadOrFail(opt.config);
  if (const auto bad = FmuRefusal(cfg))
    throw CommandError{kExitBadInput, ConfigLabel(opt.config) + ": " + bad->key + ": " + bad->message};
  const std::vector<FmuVariable> vars = FmuVariables(cfg);
  std::size_t n[3] = {0, 0, 0};
  for (const auto& v : vars) ++n[static_cast<int>(v.causality)];
  try {
    gearilc::io::WriteFmu(cfg, library, opt.out, opt.force);
  } catch (const gearilc::io::OutputRefused&) {
    throw;
  } catch (const std::exception& e) {
    throw CommandError{kExitRuntime, std::string("fmu: ") + e.what()};
  }
  std::printf("gearsim fmu %s -> %s\n", ConfigLabel(opt.config).c_str(), opt.out.c_str());
  std::printf("FMI 2.0 co-simulation, model identifier %s, GUID %s\n", gearilc::io::kFmuModelIdentifier, gearilc::io::FmuGuid(cfg).c_str());
  std::printf("%zu parameters (the config's plant keys), %zu inputs, %zu outputs:\n", n[0], n[1], n[2]);
  for (const auto& v : vars)
    if (v.causality != FmuCausality::kParameter)
      std::printf("  %-6s %-34s %s\n", v.causality == FmuCausality::kInput ? "input" : "output", v.name.c_str(),
                  v.unit.c_str());
  std::printf("communication step: a whole number of samples of %g s (sampling.rate_Hz); horizon %g s\n",
              1.0 / cfg.sampling.rate_Hz, cfg.task.horizon_s);
}

}  // namespace

void SetupFmu(CLI::App& app) {
  auto opt = std::make_shared<FmuCmdOptions>();
  auto* cmd = app.add_subcommand("fmu", "Export the plant as an FMI 2.0 co-simulation FMU (gearsim's integrator inside)");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--out", opt->out, "the FMU file to write (plant.fmu)")->required();
  AddForceFlag(cmd, &opt->force);
  cmd->callback([opt]() { Fmu(*opt); });
}

}  // namespace gearsim
