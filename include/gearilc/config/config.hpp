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
#include "gearilc/model/params.hpp"

namespace gearilc {

enum class TraceFormat { kH5, kCsv };

struct OutputOptions {
  TraceFormat format = TraceFormat::kH5;  // trace file format (summary is always JSON)
};

// the perturbation batch (section 3.6): one relative spread per factor group. The paper gives
// no numbers, only that damping, load and resistance get wider spreads; these defaults and
// their reasons are also in configs/nominal.yaml and docs/config.md.
struct PerturbOptions {
  double sigma_stiffness = 0.05;   // k_m and TVMS amplitudes: well identified from tooth geometry
  double sigma_speed = 0.05;       // omega_h and omega_l: the duty cycle's spread
  double sigma_resistance = 0.20;  // C_v and C_a: lumped, weakly identified (wider, as the paper says)
  double sigma_backlash = 0.10;    // b_half: a tolerance-class spread
  double sigma_damping = 0.20;     // c_m: lumped, weakly identified (wider)
  double sigma_load = 0.20;        // F_static: operating load (wider)
  double sigma_te = 0.10;          // e_a: manufacturing error amplitude
  double sigma_inertia_pinion = 0.03;  // J_p: from mass properties
  double sigma_inertia_gear = 0.03;    // J_g
  double noise_scale_um = 0.10;    // DTE-feedback noise amplitude = scale x |N(0, 1)|, um
  double factor_floor = 0.05;      // f_p = max(1 + sigma_p xi, floor), section 3.6
  std::uint64_t seed = 2026;       // default batch seed (--seed overrides)

  std::optional<Invalid> Check() const;
};

// the speed-channel comparators of section 3.5 (gearsim compare)
struct CompareOptions {
  double accel_bound_rad_per_s2 = 20.0;  // |a_pid| bound: ~10 % of the run-up a_cmd (209 rad/s^2)
  double pid_kp = 0.2, pid_ki = 2.0, pid_kd = 1.0e-4;   // positional PID gains (rad/s^2 per um, ...)
  double ipid_kp = 0.1, ipid_ki = 5.0, ipid_kd = 0.5e-4;  // incremental PID gains (a separate tuning)

  std::optional<Invalid> Check() const;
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
  PerturbOptions perturb;
  CompareOptions compare;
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
