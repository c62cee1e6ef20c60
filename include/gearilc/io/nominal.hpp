#pragma once
// The nominal case, compiled in: configs/nominal.yaml as it is in the source tree (one
// source: the build generates the text from that file), comments included, so a command
// run without a config has the paper's gear, and `gearsim config` can print the starting
// point of a user's own config.

#include <string>
#include <vector>

#include "gearilc/io/config.hpp"

namespace gearilc {

// the text of configs/nominal.yaml
const std::string& NominalConfigText();

// what summaries and messages name as the source of the built-in case
inline constexpr const char* kNominalSourceName = "(built-in nominal case: configs/nominal.yaml)";

// the built-in case, with --set style overrides
Config LoadNominalConfig(const std::vector<std::string>& overrides = {});

}  // namespace gearilc
