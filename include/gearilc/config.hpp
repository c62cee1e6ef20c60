#pragma once
// YAML config -> validated parameter structs. Every error names the file, the line and
// column of the offending node, the key path and what is wrong, on one line:
//   configs/x.yaml:12:5: contact.half_backlash_um: b_half must be >= 0
// The resolved config (every key, defaults filled in) is echoed as YAML, and hashed, so a
// result can always be traced back to the exact inputs that made it.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "gearilc/learner/options.hpp"
#include "gearilc/params.hpp"

namespace gearilc {

enum class TraceFormat { kH5, kCsv };

struct OutputOptions {
  TraceFormat format = TraceFormat::kH5;  // trace file format (summary is always JSON)
};

// everything one config file says
struct Config {
  std::string source;  // file name, for messages
  GearParams gear;
  ModelTerms terms;
  Task task;
  Sampling sampling;
  Windows windows;
  Numerics numerics;
  CheckOptions check;
  OutputOptions output;
  LearningOptions learning;
};

// a bad config: what() is the one-line `file:line:col: key.path: message`
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

Config LoadConfig(const std::string& path);
Config LoadConfigFromString(const std::string& yaml_text, const std::string& source_name);

// the resolved config as YAML in the config's own units (round-trips through LoadConfig)
std::string ToYaml(const Config& config);
// FNV-1a 64-bit hash of ToYaml(config), as 16 hex digits
std::string ConfigHash(const Config& config);

}  // namespace gearilc
