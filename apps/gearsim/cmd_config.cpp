// gearsim config: print the built-in nominal case (configs/nominal.yaml, with its comments),
// the starting point of a user's own config; --resolved prints what a config resolves to
// (every key, defaults filled in, the YAML the config hash is taken of)

#include <cstdio>

#include "common.hpp"
#include "gearilc/io/nominal.hpp"

namespace gearsim {

namespace {

struct ConfigOptions {
  ConfigArgs config;
  bool resolved = false;
};

}  // namespace

void SetupConfig(CLI::App& app) {
  auto opt = std::make_shared<ConfigOptions>();
  auto* cmd = app.add_subcommand(
      "config", "Print the built-in nominal config (a start for your own: gearsim config > my.yaml)");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_flag("--resolved", opt->resolved,
                "print the config (CONFIG, or the nominal case) resolved: every key, defaults filled in");
  cmd->callback([opt]() {
    if (!opt->resolved && opt->config.path.empty() && opt->config.sets.empty()) {
      std::fputs(gearilc::NominalConfigText().c_str(), stdout);
      return;
    }
    // a CONFIG or --set asks for the resolved form: there are no comments to keep
    const gearilc::Config c = LoadOrFail(opt->config, {}, /*print_derived=*/false);
    std::fputs(gearilc::ToYaml(c).c_str(), stdout);
    std::fputc('\n', stdout);
  });
}

}  // namespace gearsim
