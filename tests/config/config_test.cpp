// Bad input gets one line `file:line:col: key.path: what is wrong`; the resolved config
// round-trips.

#include <catch2/catch.hpp>

#include <fstream>
#include <regex>
#include <sstream>

#include "gearilc/config/config.hpp"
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
      {Edit("mid_end_s: 0.60", "mid_end_s: 2.5"), "windows.mid_end_s", "outside the horizon"},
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
    CHECK(std::string(e.what()).rfind("/nonexistent/x.yaml:1:1:", 0) == 0);
  }
}
