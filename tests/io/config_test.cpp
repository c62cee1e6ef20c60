// Bad input gets one line `file:line:col: key.path: what is wrong`; the resolved config
// round-trips.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "gearilc/experiments/perturb.hpp"
#include "gearilc/io/config.hpp"
#include "gearilc/io/nominal.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

std::string NominalText() {
  std::ifstream in(testing::SourcePath("configs/nominal.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the nominal text with one substring replaced (must occur)
std::string Edit(const std::string& from, const std::string& to) {
  std::string s = NominalText();
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}

std::string ErrorOf(const std::string& text) {
  try {
    LoadConfigFromString(text, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// line number (1-based) of the first occurrence of needle in text
int LineOf(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

}  // namespace

TEST_CASE("the nominal config loads and round-trips through its resolved YAML", "[config]") {
  const Config c = testing::Nominal();
  CHECK(c.gear.harmonics.size() == 2);
  CHECK(c.gear.harmonics[0].amplitude_N_per_m == Approx(0.0584 * 2.5e8));
  const Config again = LoadConfigFromString(ToYaml(c), "resolved.yaml");
  CHECK(ToYaml(again) == ToYaml(c));
  CHECK(ConfigHash(again) == ConfigHash(c));
  CHECK(ConfigHash(c).size() == 16);
}

TEST_CASE("every error is one line: file:line:col: key.path: message", "[config]") {
  const std::regex form(R"(^bad\.yaml:\d+:\d+: [A-Za-z_\.\[\]0-9()]+: [^\n]+$)");
  struct Case {
    std::string text, key, fragment;
  };
  const std::vector<Case> cases = {
      {Edit("half_backlash_um: 150.0", "half_backlash_um: -1"), "contact.half_backlash_um", ">= 0"},
      {Edit("  teeth_gear: 50 ", "  teeth_gaer: 50 "), "gear.teeth_gaer", "did you mean 'teeth_gear'"},
      {Edit("  static_N: 2500.0", "  # static_N removed"), "load.static_N", "missing required key"},
      {Edit("inertia_pinion_kg_m2: 0.0280625", "inertia_pinion_kg_m2: heavy"), "gear.inertia_pinion_kg_m2",
       "expected a number"},
      {Edit("inertia_gear_kg_m2: 0.11225", "inertia_gear_kg_m2: 0"), "gear.inertia_gear_kg_m2", "positive"},
      {Edit("mean_N_per_m: 2.5e8", "mean_N_per_m: -2.5e8"), "stiffness.mean_N_per_m", "positive"},
      {Edit("min_ratio: 0.5", "min_ratio: 1.5"), "stiffness.min_ratio", "k_min"},
      {Edit("mid_end_s: 0.60", "mid_end_s: 2.5"), "windows.mid_end_s", "the mid window [0.4, 2.5] s ends past the horizon 2 s"},
      {Edit("horizon_s: 2.0", "horizon_s: 2.00005"), "task.horizon_s", "whole number of samples"},
      {Edit("teeth_pinion: 25", "teeth_pinion: 25.5"), "gear.teeth_pinion", "expected an integer"},
      {Edit("law: unilateral", "law: sticky"), "contact.law", "expected one of"},
  };
  for (const auto& c : cases) {
    const std::string err = ErrorOf(c.text);
    INFO(err);
    CHECK(std::regex_match(err, form));
    CHECK(err.find(": " + c.key + ": ") != std::string::npos);
    CHECK(err.find(c.fragment) != std::string::npos);
  }
}

TEST_CASE("errors point at the offending line and column", "[config]") {
  const std::string text = Edit("half_backlash_um: 150.0", "half_backlash_um: -1");
  const std::string err = ErrorOf(text);
  const int line = LineOf(text, "half_backlash_um: -1");
  CHECK(err.rfind("bad.yaml:" + std::to_string(line) + ":21: ", 0) == 0);
  // a misspelled key is reported at the key itself
  const std::string t2 = Edit("  teeth_gear: 50 ", "  teeth_gaer: 50 ");
  CHECK(ErrorOf(t2).rfind("bad.yaml:" + std::to_string(LineOf(t2, "teeth_gaer")) + ":3: ", 0) == 0);
}

TEST_CASE("syntax errors and missing files are reported the same way", "[config]") {
  CHECK(ErrorOf("gear: [1, 2").rfind("bad.yaml:", 0) == 0);
  try {
    LoadConfig("/nonexistent/x.yaml");
    FAIL("no error");
  } catch (const ConfigError& e) {
    // the file, and no position (there is no line 1 to point at)
    CHECK(std::string(e.what()).rfind("/nonexistent/x.yaml: cannot open", 0) == 0);
  }
}

TEST_CASE("the document's shape: duplicates, non-scalar keys, a second document", "[config]") {
  struct Case {
    std::string text, fragment;
  };
  const std::vector<Case> cases = {
      {Edit("  module_mm: 3.0 ", "  module_mm: 3.0\n  module_mm: -5.0\n "), "gear.module_mm: given twice"},
      {NominalText() + "\ngear:\n  module_mm: 3.0\n", "gear: given twice"},
      {NominalText() + "\n---\ngear: {}\n", "a second YAML document"},
      {Edit("  module_mm: 3.0 ", "  ? [a, b]\n  : 1\n  module_mm: 3.0 "), "a key must be a plain word"},
  };
  const std::regex form(R"(^bad\.yaml:\d+:\d+: [^:]+: [^\n]+$)");
  for (const auto& c : cases) {
    const std::string err = ErrorOf(c.text);
    INFO(err);
    CHECK(std::regex_match(err, form));
    CHECK(err.find(c.fragment) != std::string::npos);
  }
}

TEST_CASE("numbers are plain decimals: no octal, no wrap, no quoted strings", "[config]") {
  struct Case {
    std::string from, to, key, fragment;
  };
  const std::vector<Case> cases = {
      {"teeth_pinion: 25", "teeth_pinion: 4294967321", "gear.teeth_pinion", "Z_p must lie in [1, 10000]"},
      {"trials: 10 ", "trials: 4294967297 ", "learning.trials", "must lie in [0, 1000]"},
      {"teeth_gear: 50", "teeth_gear: 050", "gear.teeth_gear", "leading zero"},
      {"module_mm: 3.0", "module_mm: \"3.0\"", "gear.module_mm", "quoted or tagged"},
      {"module_mm: 3.0", "module_mm: !!str 3.0", "gear.module_mm", "quoted or tagged"},
      {"module_mm: 3.0", "module_mm: .inf", "gear.module_mm", "expected a number"},
      {"max_step_s: 1.0e-4", "max_step_s: 1.0e999", "numerics.max_step_s", "finite"},
      {"noise_seed: 1", "noise_seed: 99999999999999999999", "measurement.noise_seed", "out of range"},
      {"rollback: true", "rollback: \"true\"", "learning.rollback", "true or false"},
  };
  for (const auto& c : cases) {
    const std::string err = ErrorOf(Edit(c.from, c.to));
    INFO(err);
    CHECK(err.find(": " + c.key + ": ") != std::string::npos);
    CHECK(err.find(c.fragment) != std::string::npos);
  }
}

TEST_CASE("overrides (--set) are read, validated and recorded like the file", "[config][overrides]") {
  const Config c = LoadConfigFromString(NominalText(), "n.yaml",
                                        {"contact.damping_N_s_per_m=5000", "stiffness.harmonics[1].phase_rad=0.5",
                                         "sampling.rate_Hz=20000", "numerics.rk4_step_s=5e-7"});
  CHECK(c.gear.contact_damping_N_s_per_m == 5000.0);
  CHECK(c.gear.harmonics[1].phase_rad == 0.5);
  CHECK(c.gear.harmonics[0].phase_rad == 0.2833);
  CHECK(c.sampling.rate_Hz == 20000.0);
  REQUIRE(c.overrides.size() == 4);
  CHECK(c.overrides[0] == "contact.damping_N_s_per_m=5000");
  // the last assignment wins, and a section the file lacks is made
  const Config d = LoadConfigFromString(NominalText(), "n.yaml", {"check.rel_threshold=0.1", "check.rel_threshold=0.2"});
  CHECK(d.check.rel_threshold == 0.2);
  // a list can be replaced whole
  const Config e = LoadConfigFromString(NominalText(), "n.yaml",
                                        {"stiffness.harmonics=[{order: 3, amplitude_ratio: 0.1, phase_rad: 0}]"});
  REQUIRE(e.gear.harmonics.size() == 1);
  CHECK(e.gear.harmonics[0].order == 3);
  CHECK(e.gear.harmonics[0].amplitude_N_per_m == Approx(0.1 * 2.5e8));

  auto error = [&](const std::string& set) {
    try {
      LoadConfigFromString(NominalText(), "n.yaml", {set});
    } catch (const ConfigError& err) {
      return std::string(err.what());
    }
    return std::string();
  };
  CHECK(error("contact.half_backlash_um=-1") == "--set contact.half_backlash_um=-1: b_half must be >= 0");
  CHECK(error("contact.half_backlash=1") ==
        "--set contact.half_backlash=1: unknown key (did you mean 'half_backlash_um'?)");
  CHECK(error("gear.teeth_pinion=abc").find("--set gear.teeth_pinion=abc: expected an integer") == 0);
  CHECK(error("stiffness.harmonics[5].order=1").find("no element 5") != std::string::npos);
  CHECK(error("nonsense").find("expected key.path=value") != std::string::npos);
  // a cross-field failure caused by an override names the override
  CHECK(error("task.brake_end_s=0.4") == "--set task.brake_end_s=0.4: must exceed task.accel_end_s");
}

TEST_CASE("deprecated spellings still read, and mean the same", "[config][aliases]") {
  // 0.1.0 spelled the measurement noise under learning
  const std::string old = Edit("measurement:                      # the DTE feedback the learner sees (Eq. 17)\n"
                               "  noise_um: 0.0                   # measurement noise amplitude (uniform +-), off nominally\n"
                               "  noise_seed: 1\n",
                               "");
  const std::string with_old = Edit("  rollback: true", "  rollback: true\n  noise_um: 0.25\n  noise_seed: 7");
  (void)old;
  // the edited text still holds the new section: replace it by the old spelling only
  std::string text = with_old;
  const auto pos = text.find("measurement:");
  REQUIRE(pos != std::string::npos);
  text.erase(pos, text.find("perturb:") - pos);
  const Config c = LoadConfigFromString(text, "old.yaml");
  CHECK(c.noise.amplitude_um == 0.25);
  CHECK(c.noise.seed == 7u);
  CHECK(ToYaml(c).find("measurement:\n  noise_um: 0.25\n  noise_seed: 7") != std::string::npos);
  // both spellings at once is one value given twice
  CHECK(ErrorOf(with_old).find("given twice") != std::string::npos);
}

TEST_CASE("Config::Check validates a config built in code, naming the key", "[config]") {
  Config c = testing::Nominal();
  CHECK_FALSE(c.Check().has_value());
  c.gear.half_backlash_m = -1e-6;
  REQUIRE(c.Check().has_value());
  CHECK(c.Check()->key == "contact.half_backlash_um");
  CHECK(c.Check()->message == "b_half must be >= 0");
  c = testing::Nominal();
  c.gear.harmonics[1].order = 0;
  REQUIRE(c.Check().has_value());
  CHECK(c.Check()->key == "stiffness.harmonics[1].order");
  c = testing::Nominal();
  c.learning.gamma_max = 0.001;  // below gamma0: the learner's own check
  REQUIRE(c.Check().has_value());
  CHECK(c.Check()->key == "learning.gamma_max");
  CHECK_THROWS_AS(Validate(c), ConfigError);
}

namespace {
std::string SetError(const std::vector<std::string>& sets) {
  try {
    LoadConfigFromString(NominalText(), "n.yaml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("sizes and physics past any gear are refused, not run", "[config][bounds]") {
  struct Case {
    std::string set, fragment;
  };
  const std::vector<Case> cases = {
      {"task.horizon_s=1.0e6", "sanity bound"},
      {"sampling.rate_Hz=1.0e7", "fs must be <= 1000000 (a sanity bound"},
      {"sampling.rate_Hz=1.0e-12", "fs must be >= 1"},
      {"contact.half_backlash_um=1.0e300", "sanity bound"},
      {"transmission_error.amplitude_um=1.0e6", "sanity bound"},
  };
  for (const auto& c : cases) {
    const std::string err = SetError({c.set});
    INFO(c.set << " -> " << err);
    CHECK(err.find("--set " + c.set + ": ") == 0);
    CHECK(err.find(c.fragment) != std::string::npos);
  }
  // each key in its range, together too many samples for memory
  CHECK(SetError({"task.horizon_s=300", "sampling.rate_Hz=10000"}).find("samples (T x fs + 1)") != std::string::npos);
  // a learning run keeps every trial's input (8 bytes a sample), not every trial's trace
  CHECK(SetError({"task.horizon_s=200", "learning.trials=300"}).find("keeps their executed inputs, 4.5 GiB; at most 4 GiB") !=
        std::string::npos);
  CHECK(SetError({"task.horizon_s=100", "learning.trials=30"}).empty());  // refused before the memory rule
  // a window with no sample in it would give NaN metrics
  CHECK(SetError({"windows.mid_start_s=0.40001", "windows.mid_end_s=0.40002"}).find("the mid window holds 0 samples") !=
        std::string::npos);
  // a list longer than any measured spectrum resolves
  std::string many = "[";
  for (int i = 0; i < 65; ++i) many += std::string(i ? ", " : "") + "{order: 1, amplitude_ratio: 0.001, phase_rad: 0}";
  CHECK(SetError({"stiffness.harmonics=" + many + "]"}).find("the list has 65 entries") != std::string::npos);
}

TEST_CASE("YAML that makes the parser run away is refused, not allowed to take the machine", "[config][bounds]") {
#if defined(__SANITIZE_ADDRESS__)
  SUCCEED("sanitizer builds reserve huge address ranges: the parse bound is off there, so is this test");
#else
  // yaml-cpp 0.7 allocates forever on a stray ',' at the start of a line (its issue 1040)
  const std::string err = ErrorOf(Edit("gear:\n", ",gear:\n"));
  CHECK(err.rfind("bad.yaml: (syntax): the YAML parser ran away", 0) == 0);
  // and the process is whole afterwards: a good config still loads
  CHECK(testing::Nominal().gear.teeth_pinion == 25);
#endif
}

namespace {
// a config file in a folder of its own with its tables beside it
struct TableFolder {
  std::filesystem::path dir;
  TableFolder() {
    dir = std::filesystem::temp_directory_path() / "gearsim_table_config";
    std::filesystem::create_directories(dir);
  }
  std::string Put(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};
}  // namespace

TEST_CASE("a table named by a config: relative to the config's folder, bad rows at file:line:col", "[config][tables]") {
  const TableFolder f;
  const std::string good = f.Put("speed.csv", "t_s,speed_rpm\n0,0\n1.0,600\n2.0,600\n");
  // the nominal file has a task section; a second one would be a duplicate, so override with --set
  const std::string cfg = (f.dir / "own.yaml").string();
  std::filesystem::copy_file(testing::SourcePath("configs/nominal.yaml"), cfg,
                             std::filesystem::copy_options::overwrite_existing);
  auto load = [&](const std::string& table) {
    try {
      LoadConfig(cfg, {"task.profile=table", "task.table_file=" + table});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(load(good).empty());
  const std::string back = f.Put("back.csv", "t_s,speed_rpm\n0,0\n1.0,600\n0.9,600\n2.0,600\n");
  CHECK(load(back) == back + ":4:1: task.table_file: t_s: t_s must increase strictly from row to row");
  const std::string late = f.Put("late.csv", "t_s,speed_rpm\n0.1,0\n2.0,600\n");
  CHECK(load(late) == late + ":2:1: task.table_file: t_s: the profile must start at t_s = 0");
  const std::string short_ = f.Put("short.csv", "t_s,speed_rpm\n0,0\n1.5,600\n");
  CHECK(load(short_).rfind(short_ + ":3:1: task.table_file: t_s: the profile ends at 1.5", 0) == 0);
  const std::string nan = f.Put("nan.csv", "t_s,speed_rpm\n0,0\n1.0,NaN\n2,1\n");
  CHECK(load(nan) == nan + ":3:5: task.table_file: speed_rpm: expected a number, got 'NaN'");
  const std::string cols = f.Put("cols.csv", "time,rpm\n0,0\n");
  CHECK(load(cols).find(cols + ":1:1: task.table_file: the header has no column 't_s'") == 0);
  const std::string missing = load("nowhere.csv");
  CHECK(missing.rfind("--set task.table_file=nowhere.csv: cannot open the table", 0) == 0);
  // in the file itself, a relative path is relative to the config's folder
  const std::string k = f.Put("k.csv", "mesh_phase_rad,k_N_per_m\n0,2.5e8\n2,2.6e8\n4,-2.4e8\n");
  std::string text;
  {
    std::ifstream in(testing::SourcePath("configs/nominal.yaml"));
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const auto at = text.find("stiffness:\n");
  REQUIRE(at != std::string::npos);
  text.insert(at + 11, "  model: table\n  table_file: k.csv\n");
  std::ofstream(cfg) << text;
  std::string neg;
  try {
    LoadConfig(cfg);
  } catch (const ConfigError& e) {
    neg = e.what();
  }
  // the column obeys the range of the key it replaces (stiffness.mean_N_per_m)
  CHECK(neg == k + ":4:3: stiffness.table_file: k_N_per_m: like stiffness.mean_N_per_m, k_m must be positive (got -2.4e+08)");
  f.Put("k.csv", "mesh_phase_rad,k_N_per_m\n0,2.5e8\n0.5,2.6e8\n1.0,2.4e8\n");
  try {
    LoadConfig(cfg);
    FAIL("a table over a sixth of a period was accepted");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).rfind(k + ":4:1: stiffness.table_file: mesh_phase_rad: the rows cover 1", 0) == 0);
    CHECK(std::string(e.what()).find("span one whole period") != std::string::npos);
  }
  std::filesystem::remove(f.dir / "k.csv");
  try {
    LoadConfig(cfg);
    FAIL("a missing table was accepted");
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    CHECK(m.rfind(cfg + ":", 0) == 0);
    CHECK(m.find("stiffness.table_file: cannot open the table '" + (f.dir / "k.csv").string() + "': no such file") !=
          std::string::npos);
  }
}

TEST_CASE("keys required by the chosen model, and the model-specific checks", "[config][tables]") {
  const std::string nominal = testing::SourcePath("configs/nominal.yaml");
  auto error = [&](std::vector<std::string> sets) {
    try {
      LoadConfig(nominal, sets);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error({"task.profile=constant"}).find("task.speed_rpm: missing required key") != std::string::npos);
  CHECK(error({"task.profile=constant", "task.speed_rpm=900"}).empty());
  CHECK(error({"stiffness.model=table"}).find("stiffness.table_file: missing required key") != std::string::npos);
  CHECK(error({"stiffness.model=iso6336"}).find("stiffness.iso6336: missing required key (needed when stiffness.model is iso6336)") !=
        std::string::npos);
  CHECK(error({"stiffness.model=iso6336", "stiffness.iso6336.face_width_mm=12"}).empty());
  CHECK(error({"stiffness.model=iso6336", "stiffness.iso6336.face_width_mm=12", "gear.teeth_pinion=12"})
            .find("ISO 6336: the pinion (12 teeth) would be undercut") != std::string::npos);
  CHECK(error({"load.disturbance=[{kind: harmonic, amplitude_N: 10}]"})
            .find("load.disturbance[0].frequency_Hz: a harmonic term needs") != std::string::npos);
  CHECK(error({"load.disturbance=[{kind: impulse_train, amplitude_N: 10, period_s: 0.01}]"})
            .find("load.disturbance[0].width_s: missing required key") != std::string::npos);
  CHECK(error({"load.disturbance=[{kind: step, amplitude_N: 10, time_s: 0.5}]"}).empty());
}

TEST_CASE("long tokens are refused by their length with the location, never a crash", "[config][fuzz]") {
  auto error_of = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // a 30,000-digit number in --set and in a file (std::regex recursed per character: SIGSEGV)
  const std::string digits = "0." + std::string(30000, '0') + "3";
  const std::string e1 = error_of([&] { (void)LoadNominalConfig({"gear.module_mm=" + digits}); });
  CHECK_THAT(e1, Catch::Contains("gear.module_mm") && Catch::Contains("got 30003 characters"));
  CHECK(e1.size() < 400);
  std::string text = gearilc::testing::ReadSource("configs/nominal.yaml");
  const auto at = text.find("module_mm: ");
  REQUIRE(at != std::string::npos);
  text.replace(at, text.find('\n', at) - at, "module_mm: " + digits);
  const std::string e2 = error_of([&] { (void)LoadConfigFromString(text, "big.yaml", {}); });
  CHECK_THAT(e2, Catch::StartsWith("big.yaml:") && Catch::Contains("gear.module_mm: expected a number"));
  // a 40,000-character key, in --set and in a file
  const std::string key(40000, 'k');
  const std::string e3 = error_of([&] { (void)LoadNominalConfig({"gear." + key + "=1"}); });
  CHECK_THAT(e3, Catch::Contains("40005 characters long"));
  CHECK(e3.size() < 400);
  const std::string e4 = error_of([&] { (void)LoadConfigFromString(text.substr(0, at) + key + ": 1\n", "key.yaml", {}); });
  CHECK_THAT(e4, Catch::StartsWith("key.yaml:"));
  CHECK(e4.size() < 600);
  // a long integer
  const std::string e5 = error_of([&] { (void)LoadNominalConfig({"gear.teeth_pinion=" + std::string(20000, '9')}); });
  CHECK_THAT(e5, Catch::Contains("gear.teeth_pinion"));
}

TEST_CASE("a learning window that weighs no grid sample is refused like the metric windows", "[config]") {
  try {
    (void)LoadNominalConfig({"learning.window_start_s=0.30001", "learning.window_end_s=0.30005",
                             "learning.window_ramp_s=0"});
    FAIL("accepted a learning window between two samples");
  } catch (const ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Contains("learning.window_end_s") && Catch::Contains("holds no sample"));
  }
  // one sample inside is enough
  CHECK_NOTHROW(LoadNominalConfig({"learning.window_start_s=0.29995", "learning.window_end_s=0.30005",
                                   "learning.window_ramp_s=0"}));
}

TEST_CASE("an empty list index in --set is not a key path, never an exception", "[config]") {
  std::string err;
  try {
    LoadNominalConfig({"stiffness.harmonics[].order=1"});
  } catch (const ConfigError& e) {
    err = e.what();
  }
  CHECK_THAT(err, Catch::Contains("is not a key path"));
}

TEST_CASE("an exponent without digits is no number in a config", "[config]") {
  std::string text = gearilc::testing::ReadSource("configs/nominal.yaml");
  const auto at = text.find("module_mm: 3.0");
  REQUIRE(at != std::string::npos);
  text.replace(at, 14, "module_mm: 3e");
  std::string err;
  try {
    LoadConfigFromString(text, "e.yaml", {});
  } catch (const ConfigError& e) {
    err = e.what();
  }
  CHECK_THAT(err, Catch::Contains("gear.module_mm: expected a number"));
}

TEST_CASE("a key the file does not have is named so, with the value it took, at no position", "[config]") {
  // the nominal file without its windows: they take the defaults 0.4-0.6 s
  std::string text = Edit("windows:                          # P: Sec. 3.1\n  mid_start_s: 0.40\n  mid_end_s: 0.60\n"
                          "  steady_start_s: 1.0\n", "");
  const std::string horizon = "  horizon_s: 2.0\n";
  text.replace(text.find(horizon), horizon.size(), "  horizon_s: 0.2\n");
  text.replace(text.find("accel_end_s: 0.5"), 16, "accel_end_s: 0.1");
  text.replace(text.find("brake_end_s: 0.8"), 16, "brake_end_s: 0.15");
  CHECK(ErrorOf(text) == "bad.yaml: windows.mid_start_s (not in the file; it took 0.4): the mid window [0.4, 0.6] s "
                         "starts past the horizon 0.2 s");
  // a key the file has is shown at its value, with the values compared
  CHECK(ErrorOf(Edit("mid_end_s: 0.60", "mid_end_s: 2.5")) ==
        "bad.yaml:48:14: windows.mid_end_s: the mid window [0.4, 2.5] s ends past the horizon 2 s");
  // a dict from Python is one line of JSON: no column of it locates anything
  try {
    LoadConfigFromString(R"({"task": {"horizon_s": -1}})", "(dict)");
    FAIL("a negative horizon loaded");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).rfind("(dict): task.horizon_s: ", 0) == 0);
  }
}

TEST_CASE("a constant-speed task's windows default to the steady state after task.settle_s", "[config]") {
  std::string text = NominalText();
  const auto task = text.find("task:");
  const auto sampling = text.find("sampling:");
  text.replace(task, sampling - task, "task:\n  profile: constant\n  speed_rpm: 1500\n  settle_s: 0.2\n  horizon_s: 0.5\n\n");
  for (const char* section : {"windows:", "learning:"}) {
    const auto at = text.find(section);
    text.erase(at, text.find("\n\n", at) + 2 - at);
  }
  const Config c = LoadConfigFromString(text, "constant.yaml");
  const Windows w = c.windows.Effective(c.task);
  CHECK(w.mid_start_s == 0.2);
  CHECK(w.mid_end_s == Approx(0.5).epsilon(1e-15));
  CHECK(w.steady_start_s == 0.2);
  CHECK(c.learning.window_start_s == 0.2);
  CHECK(c.learning.window_end_s == 0.5);
  CHECK(c.learning.window_ramp_s == 0.05);  // the default fits: a quarter of 0.3 s is 0.075
  // a window the file gives is the file's, shifted by the settle time as before
  const Config given = LoadConfigFromString(text, "constant.yaml", {"windows.mid_start_s=0.1"});
  CHECK(given.windows.Effective(given.task).mid_start_s == Approx(0.3));
  CHECK(given.windows.Effective(given.task).mid_end_s == Approx(0.5));
  // a short window keeps its ramp below a quarter of it
  const Config short_one = LoadConfigFromString(text, "constant.yaml", {"task.horizon_s=0.3"});
  CHECK(short_one.learning.window_ramp_s == Approx(0.025));
}

TEST_CASE("the learning window is checked only where learning runs", "[config]") {
  // a 1 s three-stage task: the default learning window (0.30-1.95 s) ends past it
  std::string text = Edit("  horizon_s: 2.0\n", "  horizon_s: 1.0\n");
  text.replace(text.find("steady_start_s: 1.0"), 19, "steady_start_s: 0.9");
  const auto at = text.find("learning:");
  text.erase(at, text.find("\n\n", at) + 2 - at);
  const std::string err = ErrorOf(text);
  CHECK(err == "bad.yaml: learning.window_end_s (not in the file; it took 1.95): the learning window [0.3, 1.95] s "
               "ends past the horizon 1 s");
  CHECK_NOTHROW(LoadConfigFromString(text, "baseline.yaml", {"learning.trials=0"}));
}

TEST_CASE("the speed-dependent load terms default to none", "[config]") {
  const Config c = LoadConfigFromString(Edit("  speed_linear_N_s_per_rad: 2.040     # C: C_v\n"
                                             "  speed_quadratic_N_s2_per_rad2: 0.04472  # C: C_a\n", ""),
                                        "no_resistance.yaml");
  CHECK(c.gear.speed_linear_N_s_per_rad == 0.0);
  CHECK(c.gear.speed_quadratic_N_s2_per_rad2 == 0.0);
  // and the paper's values where the file gives them
  CHECK(testing::Nominal().gear.speed_linear_N_s_per_rad == 2.040);
}

TEST_CASE("a drivetrain's bad values are located errors under the mesh's or element's path", "[config]") {
  auto error_of = [](const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
      (void)LoadConfigFromString(text, "dt.yaml", sets);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string good = gearilc::testing::ReadSource("configs/examples/drivetrain_nominal.yaml");
  REQUIRE(error_of(good).empty());
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    REQUIRE(at != std::string::npos);
    return t.replace(at, from.size(), to);
  };
  // a typo inside a mesh's section: its line and column, the mesh's path, the nearest key
  const std::string typo = edited("damping_N_s_per_m: 4783.0", "dampng_N_s_per_m: 4783.0");
  CHECK_THAT(error_of(typo), Catch::Matches("dt\\.yaml:\\d+:\\d+: drivetrain\\.meshes\\[0\\]\\.contact\\.dampng_N_s_per_m: "
                                            "unknown key \\(did you mean 'damping_N_s_per_m'\\?\\)"));
  // a mesh's value out of its section key's range, and a geometry key that is missing
  CHECK_THAT(error_of(edited("mean_N_per_m: 2.5e8", "mean_N_per_m: -2.5e8")),
             Catch::Contains("drivetrain.meshes[0].stiffness.mean_N_per_m: k_m must be positive"));
  CHECK_THAT(error_of(edited("module_mm: 3.0, ", "")),
             Catch::Matches("dt\\.yaml:\\d+:\\d+: drivetrain\\.meshes\\[0\\]\\.geometry\\.module_mm: missing required key"));
  // a body's inertia belongs to the body, not the geometry
  CHECK_THAT(error_of(edited("module_mm: 3.0,", "module_mm: 3.0, inertia_pinion_kg_m2: 0.1,")),
             Catch::Contains("drivetrain.meshes[0].geometry.inertia_pinion_kg_m2: unknown key"));
  // names: a mesh naming no body, a name that is no name, a body the drive does not reach
  CHECK_THAT(error_of(good, {"drivetrain.meshes[0].gear=nobody"}),
             Catch::Contains("drivetrain.meshes[0].gear=nobody: 'nobody' is not a body of drivetrain.bodies"));
  CHECK_THAT(error_of(good, {"drivetrain.bodies[1].name=2x"}), Catch::Contains("expected a name"));
  CHECK_THAT(error_of(good, {"drivetrain.bodies=[{name: pinion, inertia_kg_m2: 0.03}, {name: wheel, inertia_kg_m2: 0.1}, "
                             "{name: loose, inertia_kg_m2: 0.1}]"}),
             Catch::Contains("'loose' is joined to the drive by no shaft or mesh"));
  // a body that translates needs a bearing
  CHECK_THAT(error_of(good, {"drivetrain.bodies[0].mass_kg=3"}), Catch::Contains("no bearing holds it"));
  // the pair's sections beside a drivetrain do not apply: they warn, and are left out of the resolved YAML
  const Config c = LoadConfigFromString(good, "dt.yaml");
  CHECK(ToYaml(c).find("inertia_pinion_kg_m2") == std::string::npos);
  CHECK(ToYaml(LoadConfigFromString(ToYaml(c), "resolved.yaml")) == ToYaml(c));  // it round-trips
}

TEST_CASE("a planetary set is shown as written, hashed with its expansion, and located in errors", "[config][planetary_set]") {
  const std::string text = gearilc::testing::ReadSource("configs/examples/planetary.yaml");
  const Config c = LoadConfigFromString(text, "ps.yaml");
  REQUIRE(c.drivetrain.meshes.size() == 10);
  const std::string yaml = ToYaml(c);
  CHECK(yaml.find("planetary_sets:") != std::string::npos);
  CHECK(yaml.find("ps1.sun_planet1") == std::string::npos);  // the expansion is not shown
  CHECK(yaml.find("ps1.planet1") == std::string::npos);
  const Config again = LoadConfigFromString(yaml, "resolved.yaml");
  CHECK(ToYaml(again) == yaml);
  CHECK(ConfigHash(again) == ConfigHash(c));
  // the hash follows a set's value, and what the set expanded into
  CHECK(ConfigHash(LoadConfigFromString(text, "ps.yaml", {"drivetrain.planetary_sets[0].ring_planet.contact.half_backlash_um=60"})) !=
        ConfigHash(c));
  Config changed = c;
  changed.drivetrain.meshes[3].params.half_backlash_m *= 2.0;
  CHECK(ConfigHash(changed) != ConfigHash(c));

  auto error_of = [&](const std::string& t, const std::vector<std::string>& sets = {}) -> std::string {
    try {
      LoadConfigFromString(t, "ps.yaml", sets);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string s = text;
    const auto pos = s.find(from);
    REQUIRE(pos != std::string::npos);
    return s.replace(pos, from.size(), to);
  };
  // a value inside a set's mesh section, at its line and column
  const std::string backlash = edit("contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}\n      ring_planet",
                                    "contact: {half_backlash_um: -5.0, damping_N_s_per_m: 1000.0}\n      ring_planet");
  CHECK_THAT(error_of(backlash),
             Catch::Matches("ps\\.yaml:" + std::to_string(LineOf(backlash, "half_backlash_um: -5.0")) +
                            ":\\d+: drivetrain\\.planetary_sets\\[0\\]\\.sun_planet\\.contact\\.half_backlash_um: .*"));
  // a typo in the planets' mapping, with the name meant
  const std::string typo = edit("        mass_kg: 0.66", "        mass_kgg: 0.66");
  CHECK_THAT(error_of(typo), Catch::Matches("ps\\.yaml:\\d+:\\d+: drivetrain\\.planetary_sets\\[0\\]\\.planets\\.mass_kgg: "
                                            "unknown key \\(did you mean 'mass_kg'\\?\\)"));
  CHECK_THAT(error_of(edit("        teeth: 21\n", "")),
             Catch::Contains("drivetrain.planetary_sets[0].planets.teeth: missing required key"));
  CHECK_THAT(error_of(text, {"drivetrain.planetary_sets[0].sun_planet.geometry={module_mm: 3}"}),
             Catch::Contains("a set's meshes take the set's geometry"));
  CHECK_THAT(error_of(text, {"drivetrain.planetary_sets[0].sun_planet.contact.half_backlash_um=-1"}),
             Catch::Contains("--set drivetrain.planetary_sets[0].sun_planet.contact.half_backlash_um=-1: b_half must be >= 0"));
  CHECK_THAT(error_of(text, {"drivetrain.planetary_sets[0].planets.angles_deg={a: 1}"}),
             Catch::Contains("expected a sequence of numbers, one per planet, or null"));
}

TEST_CASE("a perturbed planetary case's resolved YAML shows the set it ran", "[config][planetary_set][perturb]") {
  // perturb scales the set with its expansion: the case's YAML, read back, runs the same
  // drivetrain, so the case's hash (of the expansion too) is the hash of its YAML
  const Config c = LoadConfig(gearilc::testing::SourcePath("configs/examples/planetary.yaml"));
  PerturbOptions o;
  for (long k : {0L, 3L}) {
    const CaseDraw d = DrawCase(o, 7, k);
    const Config perturbed = WithProblem(c, ApplyDraw(c, d, 7, k));
    const Config again = LoadConfigFromString(ToYaml(perturbed), "case.yaml");
    INFO("case " << k);
    CHECK(ConfigHash(again) == ConfigHash(perturbed));
    CHECK(ConfigHash(perturbed) != ConfigHash(c));
    REQUIRE(again.drivetrain.meshes.size() == perturbed.drivetrain.meshes.size());
    for (std::size_t m = 0; m < again.drivetrain.meshes.size(); ++m)
      CHECK(again.drivetrain.meshes[m].params.mesh_stiffness_N_per_m == perturbed.drivetrain.meshes[m].params.mesh_stiffness_N_per_m);
    for (std::size_t b = 0; b < again.drivetrain.bodies.size(); ++b)
      CHECK(again.drivetrain.bodies[b].inertia_kg_m2 == perturbed.drivetrain.bodies[b].inertia_kg_m2);
  }
}
