#pragma once
// YAML config -> one validated Config. Every error names the file, the line and column of
// the offending node, the key path and what is wrong, on one line:
//   configs/x.yaml:12:5: contact.half_backlash_um: b_half must be >= 0
// an override given on the command line is named instead of a file position:
//   --set contact.half_backlash_um=-1: b_half must be >= 0
// The resolved config (every key, defaults filled in) is echoed as YAML and hashed, so a
// result can always be traced back to the exact inputs that made it. Every key is an entry
// of the key table (key_table.hpp).

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gearilc/experiments/control_options.hpp"  // options only: config needs no experiment
#include "gearilc/experiments/options.hpp"
#include "gearilc/io/options.hpp"
#include "gearilc/learner/options.hpp"
#include "gearilc/model/drivetrain.hpp"
#include "gearilc/model/params.hpp"

namespace gearilc {

// everything one config file says
struct Config {
  std::string source;                  // file name, for messages ("-": standard input)
  std::vector<std::string> overrides;  // the --set key.path=value assignments applied, in order
  GearParams gear;
  ModelTerms terms;
  Task task;
  Sampling sampling;
  Windows windows;
  Numerics numerics;
  CheckOptions check;
  OutputOptions output;
  learner::Options learning;
  NoiseOptions noise;
  PerturbOptions perturb;
  CompareOptions compare;
  ControlOptions control;  // the force channel: feedback u_fb and the actuator
  DrivetrainParams drivetrain;  // empty: the paper's pair of the sections gear ... load

  // the one validation: every key's range (key table), then what relates keys to each
  // other; the key path and a sentence, or nullopt. The loader calls it, and so do the
  // library's entry points (RunTrial, RunLearning, ...) for a Config built in code.
  std::optional<Invalid> Check() const;
  // the mesh the flat signals and the learner belong to: the pair's gear, or the
  // drivetrain's controlled mesh (learning.mesh, default the first)
  const GearParams& ControlledGear() const {
    if (drivetrain.empty()) return gear;
    const int m = drivetrain.controlled_mesh.empty() ? 0 : drivetrain.MeshIndex(drivetrain.controlled_mesh);
    return drivetrain.meshes[static_cast<std::size_t>(m < 0 ? 0 : m)].params;
  }
};

// a bad config: what() is the one-line `file:line:col: key.path: message`
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// path "-" reads standard input; overrides are "key.path=value" (value is YAML), applied
// in order over the file and validated like it
Config LoadConfig(const std::string& path, const std::vector<std::string>& overrides = {});
Config LoadConfigFromString(const std::string& yaml_text, const std::string& source_name,
                            const std::vector<std::string>& overrides = {});

// throws ConfigError ("key.path: message") when config.Check() fails
void Validate(const Config& config);

// the resolved config as YAML in the config's own units (round-trips through LoadConfig)
std::string ToYaml(const Config& config);
// FNV-1a 64-bit hash of ToYaml(config) (its tables by their content), as 16 hex digits
std::string ConfigHash(const Config& config);
// FNV-1a 64-bit of any bytes, as 16 hex digits (the config hash, the batch and sweep keys)
std::string Fnv1a(const std::string& bytes);

}  // namespace gearilc
