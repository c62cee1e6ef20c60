// The targets file of gearsim calibrate: the fields, the config reader's rules for its values,
// and errors at file:line:col.

#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "gearilc/io/config.hpp"
#include "gearilc/io/nominal.hpp"
#include "gearilc/io/targets.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {
// the error's one line; a failure that is not a ConfigError (a yaml-cpp exception) says so
std::string ErrorOf(const std::string& text) {
  try {
    LoadCalibrationSpecFromString(text, "t.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a ConfigError: ") + e.what();
  }
  return "";
}
bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// a parameter line and a target line, the rest of the file after them
const std::string kParameters = "parameters:\n  - {key: contact.damping_N_s_per_m, min: 1000, max: 20000}\n";
const std::string kTarget = "targets:\n  - {metric: dte_ac_rms_um, value: 1}\n";

// a measured series in a folder of this process's own
std::string PutCsv(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("gearsim_targets_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}
}  // namespace

TEST_CASE("a targets file: parameters with bounds and scale, targets with case, metric, weight", "[targets]") {
  const auto s = LoadCalibrationSpecFromString(
      "parameters:\n"
      "  - {key: contact.damping_N_s_per_m, min: 1000, max: 20000, scale: log}\n"
      "  - {key: \"stiffness.harmonics[1].phase_rad\", min: -1, max: 1}\n"
      "targets:\n"
      "  - {case: full, metric: dte_ac_rms_um, value: 19.39}\n"
      "  - {case: no_tvms, metric: mesh_force_ac_rms_kN, value: 1.176, weight: 2}\n"
      "options: {seed: 7, target_tolerance: 0.02, global_evaluations: 0, local_evaluations: 1000000}\n",
      "t.yaml");
  REQUIRE(s.parameters.size() == 2);
  CHECK(s.parameters[0].log);
  CHECK_FALSE(s.parameters[1].log);
  REQUIRE(s.targets.size() == 2);
  CHECK(s.targets[1].case_name == "no_tvms");
  CHECK(s.targets[1].weight == 2.0);
  CHECK(s.targets[0].line == 5);
  CHECK(s.seed == 7);
  CHECK(s.target_tolerance == 0.02);
  CHECK(s.global_evaluations == 0);  // the default
  CHECK(s.local_evaluations == 1000000);
}

TEST_CASE("the shipped targets file reads under the config reader's rules", "[targets]") {
  const auto s = LoadCalibrationSpec(testing::SourcePath("configs/calibration/paper.yaml"));
  CHECK(s.parameters.size() == 7);
  CHECK(s.targets.size() == 18);
  const Config base = LoadNominalConfig();
  const ProblemMaker make = [](const std::vector<std::string>& o) { return LoadNominalConfig(o); };
  CHECK(CalibrationStart(s, base, make, testing::SourcePath("configs/calibration/paper.yaml")).size() == 7);
}

TEST_CASE("a bad targets file is one line at its position", "[targets]") {
  const std::string p = kParameters;
  CHECK(ErrorOf(p + "targets:\n  - {case: fool, metric: dte_ac_rms_um, value: 1}\n")
            .rfind("t.yaml:4:12: targets[0].case: 'fool' is not a case", 0) == 0);
  CHECK(ErrorOf(p + "targets:\n  - {metric: dte_rms, value: 1}\n").rfind("t.yaml:4:14: targets[0].metric:", 0) == 0);
  CHECK(ErrorOf("parameters:\n  - {key: contact.law, min: 0, max: 1}\ntargets:\n  - {metric: dte_ac_rms_um, value: 1}\n")
            .find("not a numeric config key") != std::string::npos);
  // an integer key would be handed non-integer values by the search: refused at the key
  CHECK(ErrorOf("parameters:\n  - {key: learning.trials, min: 2, max: 8}\ntargets:\n  - {metric: dte_ac_rms_um, value: 1}\n")
            .rfind("t.yaml:2:11: parameters[0].key: learning.trials takes integers", 0) == 0);
  CHECK(ErrorOf("parameters:\n  - {key: contact.damping_N_s_per_m, min: 5, max: 2}\ntargets:\n"
                "  - {metric: dte_ac_rms_um, value: 1}\n")
            .rfind("t.yaml:2:51: parameters[0].max: must exceed min", 0) == 0);
  CHECK(ErrorOf(p).find("targets: a non-empty list") != std::string::npos);
  CHECK(ErrorOf(p + "targets:\n  - {trace: nowhere.csv, column: dte_um}\n").find("cannot open") != std::string::npos);
}

// the config reader refuses a quoted number (yaml-cpp would read '3000' as 3000)
TEST_CASE("a targets file's numbers are plain decimals, as in a config", "[targets]") {
  CHECK(StartsWith(ErrorOf("parameters:\n  - {key: contact.damping_N_s_per_m, min: '3000', max: 20000}\n" + kTarget),
                   "t.yaml:2:43: parameters[0].min: expected a number, got the string '3000' (quoted or tagged)"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: \"19.4\"}\n"),
                   "t.yaml:4:36: targets[0].value: expected a number, got the string '19.4'"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 1, weight: !!float 2}\n"),
                   "t.yaml:4:47: targets[0].weight: expected a number, got the string '2' (quoted or tagged)"));
  CHECK(StartsWith(ErrorOf(kParameters + kTarget + "options: {seed: '7'}\n"),
                   "t.yaml:5:17: options.seed: expected an integer, got the string '7'"));
}

TEST_CASE("a targets file gives each key once, and an unknown key with the nearest", "[targets]") {
  // yaml-cpp keeps both pairs, and node["value"] reads the first: the second was silently lost
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 1, value: 2}\n"),
                   "t.yaml:4:39: targets[0].value: given twice (first at line 4)"));
  CHECK(StartsWith(ErrorOf(kParameters + kTarget + "parameters:\n  - {key: contact.damping_N_s_per_m, min: 1, max: 2}\n"),
                   "t.yaml:5:1: parameters: given twice (first at line 1)"));
  CHECK(StartsWith(ErrorOf(kParameters + kTarget + "options:\n  seed: 1\n  seed: 2\n"),
                   "t.yaml:7:3: options.seed: given twice (first at line 6)"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 1, wieght: 2}\n"),
                   "t.yaml:4:39: targets[0].wieght: unknown key (did you mean 'weight'?)"));
  CHECK(StartsWith(ErrorOf(kParameters + kTarget + "option: {seed: 1}\n"),
                   "t.yaml:5:1: option: unknown key (did you mean 'options'?)"));
  // a second document was ignored
  CHECK(StartsWith(ErrorOf(kParameters + kTarget + "---\noptions: {seed: 3}\n"),
                   "t.yaml:6:1: (top level): a second YAML document"));
  // column and loss on a metric target were ignored
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 1, column: dte_um}\n"),
                   "t.yaml:4:47: targets[0].column: column and loss belong to a trace target"));
}

TEST_CASE("a targets file's integer options have ranges, as a config's integer keys", "[targets]") {
  const std::string head = kParameters + kTarget;
  // -5 was read and then taken as the default; 2.5 truncated; 99999999999999999999 overflowed a long
  CHECK(StartsWith(ErrorOf(head + "options: {global_evaluations: -5}\n"),
                   "t.yaml:5:31: options.global_evaluations: must lie in [0, 1000000] (0: the default"));
  CHECK(StartsWith(ErrorOf(head + "options: {global_evaluations: 99999999999999999999}\n"),
                   "t.yaml:5:31: options.global_evaluations: the integer '99999999999999999999' is out of range"));
  CHECK(StartsWith(ErrorOf(head + "options: {global_evaluations: 2.5}\n"),
                   "t.yaml:5:31: options.global_evaluations: expected an integer, got '2.5'"));
  CHECK(StartsWith(ErrorOf(head + "options: {local_evaluations: 1000001}\n"),
                   "t.yaml:5:30: options.local_evaluations: must lie in [0, 1000000] (0: the default, 30 global and 60 "
                   "local per parameter; a sanity bound:"));
  CHECK(StartsWith(ErrorOf(head + "options: {local_evaluations: 010}\n"),
                   "t.yaml:5:30: options.local_evaluations: expected a decimal integer, got '010' (a leading zero"));
  // -1 became 2^64 - 1 by a cast of a negative double (undefined behaviour)
  CHECK(StartsWith(ErrorOf(head + "options: {seed: -1}\n"), "t.yaml:5:17: options.seed: must be >= 0"));
  CHECK(StartsWith(ErrorOf(head + "options: {seed: 18446744073709551616}\n"),
                   "t.yaml:5:17: options.seed: the integer '18446744073709551616' is out of range"));
  CHECK(StartsWith(ErrorOf(head + "options: {target_tolerance: 0}\n"),
                   "t.yaml:5:29: options.target_tolerance: must be positive"));
  CHECK(LoadCalibrationSpecFromString(head + "options: {seed: 9223372036854775807}\n", "t.yaml").seed ==
        9223372036854775807ULL);
}

TEST_CASE("a target's value keeps its metric's sign: an RMS, a peak, a count is never negative", "[targets]") {
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: -19.39}\n"),
                   "t.yaml:4:36: targets[0].value: must be >= 0 (dte_ac_rms_um is an RMS)"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {case: no_tvms, metric: mesh_force_ac_rms_kN, value: -1.176}\n"),
                   "t.yaml:4:58: targets[0].value: must be >= 0 (mesh_force_ac_rms_kN is an RMS)"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: contact_loss_pct, value: 120}\n"),
                   "t.yaml:4:39: targets[0].value: must lie in [0, 100] (contact_loss_pct is a percentage of the window)"));
  // every per-trial metric is non-negative by nature (a new one that is not: give it its rule in targets.cpp)
  for (const auto& m : MetricNames()) {
    INFO(m);
    const std::string e = ErrorOf(kParameters + "targets:\n  - {metric: " + m + ", value: -1}\n");
    CHECK(StartsWith(e, "t.yaml:4:" + std::to_string(23 + m.size()) + ": targets[0].value: must "));
    CHECK(e.find(" (" + m + " is ") != std::string::npos);
    CHECK(ErrorOf(kParameters + "targets:\n  - {metric: " + m + ", value: 0, relative: false}\n").empty());
  }
}

TEST_CASE("a relative residual's target has a scale: a value of 0 or an all-zero series is refused", "[targets]") {
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 0}\n"),
                   "t.yaml:4:36: targets[0].value: the target has no scale: a relative residual divides by |value|"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: -0.0}\n"),
                   "t.yaml:4:36: targets[0].value: the target has no scale"));
  CHECK(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 0, relative: false}\n").empty());
  // the series' RMS is the scale of a trace target's relative residual
  const std::string zero = PutCsv("zero.csv", "t_s,dte_um,F_mesh_N\n0,0,5\n0.1,0,5\n0.2,-0,5\n");
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {trace: \"" + zero + "\", column: dte_um}\n"),
                   "t.yaml:4:13: targets[0].trace: the target has no scale: its dte_um is zero throughout"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {relative: true, trace: \"" + zero + "\", column: dte_um}\n"),
                   "t.yaml:4:29: targets[0].trace: the target has no scale"));
  CHECK(ErrorOf(kParameters + "targets:\n  - {trace: \"" + zero + "\", column: dte_um, relative: false}\n").empty());
  CHECK(ErrorOf(kParameters + "targets:\n  - {trace: \"" + zero + "\", column: F_mesh_N}\n").empty());
}

TEST_CASE("every targets-file error names its line and column", "[targets]") {
  // relative: maybe escaped as yaml-cpp's bad conversion, not a ConfigError (exit 4, no file name)
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 1, relative: maybe}\n"),
                   "t.yaml:4:49: targets[0].relative: expected true or false, got 'maybe'"));
  // a bound outside the key's own range was named by gearsim calibrate without a position
  CHECK(StartsWith(ErrorOf("parameters:\n  - {key: contact.damping_N_s_per_m, min: -5, max: 1}\n" + kTarget),
                   "t.yaml:2:43: parameters[0].min: a bound outside the range of contact.damping_N_s_per_m: c_m must "
                   "be >= 0"));
  // against the config: a list element it does not have, a bound a relation between keys refuses
  const Config base = LoadNominalConfig();
  const ProblemMaker make = [](const std::vector<std::string>& o) { return LoadNominalConfig(o); };
  auto start_error = [&](const std::string& text) -> std::string {
    try {
      CalibrationStartFromString(LoadCalibrationSpecFromString(text, "t.yaml"), base, make, text, "t.yaml");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  CHECK(StartsWith(start_error("parameters:\n  - {key: contact.damping_N_s_per_m, min: 1000, max: 20000}\n"
                               "  - {key: \"stiffness.harmonics[9].phase_rad\", min: -1, max: 1}\n" + kTarget),
                   "t.yaml:3:11: parameters[1].key: stiffness.harmonics[9].phase_rad is not in the config"));
  CHECK(StartsWith(start_error("parameters:\n  - {key: learning.window_end_s, min: 1, max: 5}\n" + kTarget),
                   "t.yaml:2:47: parameters[0].max: the config refuses this bound (--set learning.window_end_s=5: "));
  const std::string good = "parameters:\n  - {key: contact.damping_N_s_per_m, min: 1000, max: 2000}\n" + kTarget;
  const auto x0 = CalibrationStartFromString(LoadCalibrationSpecFromString(good, "t.yaml"), base, make, good, "t.yaml");
  REQUIRE(x0.size() == 1);
  CHECK(x0[0] >= 1000);
  CHECK(x0[0] <= 2000);
}

TEST_CASE("a targets file is read by the config's reader: its table's ranges, choices and shapes", "[targets]") {
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 1, weight: 0}\n"),
                   "t.yaml:4:47: targets[0].weight: must be positive"));
  CHECK(StartsWith(ErrorOf("parameters:\n  - {key: contact.damping_N_s_per_m, min: 1000, max: 20000, scale: lg}\n" + kTarget),
                   "t.yaml:2:68: parameters[0].scale: expected one of linear, log, got 'lg'"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {trace: x.csv, column: dte_um, loss: mse}\n"),
                   "t.yaml:4:42: targets[0].loss: expected one of rms, got 'mse'"));
  CHECK(StartsWith(ErrorOf("parameters: {key: x}\n" + kTarget), "t.yaml:1:13: parameters: expected a sequence, got a mapping"));
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - [1, 2]\n"), "t.yaml:4:5: targets[0]: expected a mapping, got a sequence"));
  CHECK(StartsWith(ErrorOf(kParameters + kTarget + "options: {target_tolerance: 1, sede: 2}\n"),
                   "t.yaml:5:32: options.sede: unknown key (did you mean 'seed'?)"));
  // no near name: a targets level is small, so its names are listed
  CHECK(StartsWith(ErrorOf(kParameters + "targets:\n  - {metric: dte_ac_rms_um, value: 1, qqqqqq: 2}\n"),
                   "t.yaml:4:39: targets[0].qqqqqq: unknown key (expected one of case, column, loss, metric, relative, "
                   "trace, value, weight)"));
}
