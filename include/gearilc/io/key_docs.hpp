#pragma once
// The config's reference, generated from the key table: docs/config.md for people and a
// JSON Schema (docs/gearsim.schema.json) for editors (a YAML language server completes and
// checks a config with it). A test regenerates both and fails when the committed files
// are stale.

#include <string>

namespace gearilc::config {

std::string KeysMarkdown();
std::string KeysJsonSchema();
// one line per key: path, unit, default, range (for `gearsim keys`)
std::string KeysText();

}  // namespace gearilc::config
