#pragma once
// YAML config -> one validated Config. Every error names the file, the line and column of
// the offending node, the key path and what is wrong, on one line:
//   configs/x.yaml:12:5: contact.half_backlash_um: b_half must be >= 0
// an override given on the command line is named instead of a file position:
//   --set contact.half_backlash_um=-1: b_half must be >= 0
// The resolved config (every key, defaults filled in) is echoed as YAML and hashed, so a
// result can always be traced back to the exact inputs that made it. Every key is an entry
// of the key table (keys.hpp), read by the one reader (config/reader.hpp).

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/options.hpp"
#include "gearilc/experiments/problem.hpp"
#include "gearilc/io/options.hpp"

namespace gearilc {

// everything one config file says: a learning problem (the plant, its task, grid and
// numerics, the force channel, the learner), and the options of the experiments and writers
struct Config : LearningProblem {
  std::string source;                  // file name, for messages ("-": standard input)
  std::vector<std::string> overrides;  // the --set key.path=value assignments applied, in order
  OutputOptions output;
  PerturbOptions perturb;
  CompareOptions compare;

  // the one validation: every key's range (key table), then what relates keys to each
  // other (LearningProblem::Check); the key path and a sentence, or nullopt. The loader calls
  // it; a Config built or changed in code is checked by Validate.
  std::optional<Invalid> Check() const;
};

// path "-" reads standard input; overrides are "key.path=value" (value is YAML), applied
// in order over the file and validated like it
Config LoadConfig(const std::string& path, const std::vector<std::string>& overrides = {});
Config LoadConfigFromString(const std::string& yaml_text, const std::string& source_name,
                            const std::vector<std::string>& overrides = {});

// the config with its learning problem replaced (a perturbation case's): its source, its
// overrides and the options of the experiments and writers stay
Config WithProblem(const Config& config, const LearningProblem& problem);

// throws ConfigError ("key.path: message") when config.Check() fails
void Validate(const Config& config);

// the resolved config as YAML in the config's own units (round-trips through LoadConfig)
std::string ToYaml(const Config& config);
// FNV-1a 64-bit hash of ToYaml(config) (its tables by their content), as 16 hex digits
std::string ConfigHash(const Config& config);
// FNV-1a 64-bit of any bytes, as 16 hex digits (the config hash, the batch and sweep keys)
std::string Fnv1a(const std::string& bytes);

}  // namespace gearilc
