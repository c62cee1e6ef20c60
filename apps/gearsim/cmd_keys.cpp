// gearsim keys: every config key with its unit, default and range, from the key table;
// --markdown and --schema print docs/config.md and docs/gearsim.schema.json

#include <cstdio>

#include "common.hpp"
#include "gearilc/io/key_docs.hpp"

namespace gearsim {

namespace {

struct KeysOptions {
  bool markdown = false;
  bool schema = false;
};

}  // namespace

void SetupKeys(CLI::App& app) {
  auto opt = std::make_shared<KeysOptions>();
  auto* cmd = app.add_subcommand("keys", "List every config key (unit, default, allowed values)");
  auto* md = cmd->add_flag("--markdown", opt->markdown, "print the config reference page (docs/config.md)");
  cmd->add_flag("--schema", opt->schema, "print the JSON Schema of a config (docs/gearsim.schema.json)")
      ->excludes(md);
  cmd->callback([opt]() {
    const std::string text = opt->markdown ? gearilc::config::KeysMarkdown()
                             : opt->schema ? gearilc::config::KeysJsonSchema()
                                           : gearilc::config::KeysText();
    std::fputs(text.c_str(), stdout);
  });
}

}  // namespace gearsim
