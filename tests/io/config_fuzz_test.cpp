// A fuzz of the config loader: structure-aware mutations of the nominal config (values
// replaced by numbers of every size, words, quoted strings, lists, maps, nothing; keys
// misspelt, lines duplicated, deleted or re-indented) through the real loader. Every
// mutant must either load into a config that passes Config::Check and round-trips, or be
// refused with one line `file:line:col: key.path: message`; nothing else (another
// exception, a crash, a multi-line message) is allowed. GEARSIM_FUZZ_CASES sets the
// count (ctest runs the default; more on demand, e.g. GEARSIM_FUZZ_CASES=20000), and
// GEARSIM_FUZZ_RUN=1 also simulates every loaded config of up to 40,001 samples.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/metrics/metrics.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}

// CSV tables that break the readers' limits: a 10 MB line, a 30,000-digit value, values far
// outside the keys they replace (written once, named by path in the values below)
std::string Table(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("gearsim_fuzz_" + name + ".csv")).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const std::vector<std::string>& Values() {
  static const std::vector<std::string> v = {
      // long tokens: std::regex recursed once per character on these (SIGSEGV)
      "0." + std::string(30000, '0') + "3", std::string(40000, '9'), std::string(5000, 'x'),
      Table("longline", "pinion_angle_rad,te_um\n0," + std::string(10 << 20, '1') + "\n"),
      Table("longvalue", "t_s,speed_rpm\n0,0." + std::string(30000, '0') + "1\n2,10\n"),
      Table("huge_te", "pinion_angle_rad,te_um\n0,1\n2,1e300\n4,1\n"),
      Table("huge_k", "mesh_phase_rad,k_N_per_m\n0,1e300\n3,2e8\n"),
      Table("huge_speed", "t_s,speed_rpm\n0,0\n1,1e300\n3,10\n"),
      Table("huge_force", "t_s,F_N\n0,0\n1,1e300\n"),
      Table("nperum", "mesh_phase_rad,k_N_per_m\n0,250\n2,300\n4,280\n"),
      "0", "-1", "1", "-0.0", "1e-300", "1e300", "-1e300", "1.0e999", "4294967321", "-4294967297", "050", "0x1F",
      ".inf", "-.inf", ".nan", "nan", "\"3.0\"", "'abc'", "!!str 3.0", "true", "no", "~", "", "[]", "[1, 2]", "{}",
      "{a: 1}", "abc", "1_000", "2.5.1", "+", "- 1", "1e", "9223372036854775807", "9223372036854775808",
      "0.0001", "1000000", "3600", "1e6", "[{order: 1}]", "unilateral", "linear", "rk4", "bdf", "csv"};
  return v;
}

std::string Mutate(std::vector<std::string> lines, std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, lines.size() - 1);
  const int kind = static_cast<int>(rng() % 8);
  std::size_t i = pick(rng);
  for (int tries = 0; tries < 20 && lines[i].find(':') == std::string::npos; ++tries) i = pick(rng);
  std::string& l = lines[i];
  const auto colon = l.find(':');
  switch (kind) {
    case 0:
    case 1:
    case 2:  // a value replaced
      if (colon != std::string::npos) {
        const auto hash = l.find('#', colon);
        l = l.substr(0, colon + 1) + " " + Values()[rng() % Values().size()] +
            (hash == std::string::npos ? "" : "  " + l.substr(hash));
      }
      break;
    case 3:  // a key misspelt, or (1 in 8) replaced by a 40,000-character one
      if (colon != std::string::npos && colon > 2) {
        if (rng() % 8 == 0) l = std::string(l.size() - l.substr(l.find_first_not_of(' ')).size(), ' ') +
                                std::string(40000, 'k') + l.substr(colon);
        else l[colon - 1 - rng() % 2] = static_cast<char>('a' + rng() % 26);
      }
      break;
    case 4:  // a line duplicated
      lines.insert(lines.begin() + static_cast<long>(i), l);
      break;
    case 5:  // a line deleted
      lines.erase(lines.begin() + static_cast<long>(i));
      break;
    case 6:  // indentation changed
      l = (rng() % 2 ? "  " : "") + l.substr(l.find_first_not_of(' ') == std::string::npos ? 0 : std::min<std::size_t>(2, l.find_first_not_of(' ')));
      break;
    default:  // a stray character
      l.insert(rng() % (l.size() + 1), 1, "{}[]:,&*!|>'\"%@`-?"[rng() % 18]);
      break;
  }
  return Join(lines);
}

}  // namespace

TEST_CASE("fuzz: every mutated config loads cleanly or is refused in one located line", "[config][fuzz]") {
  std::ifstream in(testing::SourcePath("configs/nominal.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  const auto lines = Lines(ss.str());
  const char* env = std::getenv("GEARSIM_FUZZ_CASES");
  const long n = env ? std::atol(env) : 1500;
  std::mt19937_64 rng(20261212);
  const std::regex located(R"(^fuzz\.yaml:\d+:\d+: [^\n]+: [^\n]+$)");
  long loaded = 0, refused = 0, simulated = 0, solver_failures = 0;
  const bool run_trials = std::getenv("GEARSIM_FUZZ_RUN") != nullptr;
  for (long c = 0; c < n; ++c) {
    std::string text = Mutate(lines, rng);
    if (rng() % 4 == 0) text = Mutate(Lines(text), rng);  // sometimes two mutations
    INFO("mutant " << c << ":\n" << text);
    try {
      const Config cfg = LoadConfigFromString(text, "fuzz.yaml");
      ++loaded;
      INFO(text);
      REQUIRE_FALSE(cfg.Check().has_value());
      REQUIRE(ToYaml(LoadConfigFromString(ToYaml(cfg), "resolved.yaml")) == ToYaml(cfg));
      // what a loaded config may cost: within the memory bound
      REQUIRE(cfg.task.horizon_s * cfg.sampling.rate_Hz + 1 <= Sampling::kMaxSamples);
      // GEARSIM_FUZZ_RUN=1: simulate it too (a baseline trial up to 40,001 samples): it ends
      // with finite metrics or a SolverFailure, never a signal or a NaN
      if (run_trials && cfg.task.horizon_s * cfg.sampling.rate_Hz + 1 <= 40001) {
        try {
          const TrialOutcome o = RunTrial(cfg, "fuzz", false);
          for (const auto& [name, v] : MetricValues(o.metrics)) {
            INFO(name);
            REQUIRE(std::isfinite(v));
          }
          ++simulated;
        } catch (const SolverFailure&) {
          ++solver_failures;
        }
      }
    } catch (const ConfigError& e) {
      ++refused;
      INFO(text);
      INFO("the error: " << e.what());
      // one located line, short (a long token is quoted shortened, not in full)
      REQUIRE(e.what()[0] != '\0');
      REQUIRE(std::string(e.what()).size() < 2000);
      REQUIRE(std::regex_match(std::string(e.what()).substr(0, 1500), located));
    }
  }
  std::printf("fuzz: %ld mutated configs, %ld loaded, %ld refused in one located line", n, loaded, refused);
  if (run_trials) std::printf("; %ld simulated with finite metrics, %ld solver failures", simulated, solver_failures);
  std::printf("\n");
  CHECK(loaded > n / 20);   // the mutations leave some configs valid ...
  CHECK(refused > n / 2);   // ... and break most
}
