#pragma once
// summary.json: every command's results as JSON with stable key names, and the one header
// every summary starts with (schema version, gearsim version, the command line, UTC time,
// the config's source, hash and overrides). The results are plain structs computed by the
// experiments; this is the only place they become JSON.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/compare.hpp"
#include "gearilc/experiments/learning.hpp"
#include "gearilc/experiments/modes.hpp"
#include "gearilc/experiments/perturb.hpp"
#include "gearilc/experiments/trial.hpp"

namespace gearilc::io {

using Json = nlohmann::ordered_json;

// bumped when a key of a summary changes meaning or moves (added keys do not bump it)
inline constexpr int kSummarySchemaVersion = 1;

// how the command was invoked
struct Invocation {
  std::string command;            // run, ablate, compare, perturb, merge
  std::vector<std::string> argv;  // the whole command line
};

Json SummaryHeader(const Invocation& inv, const std::string& config_source, const std::string& config_hash,
                   const std::vector<std::string>& overrides);
Json SummaryHeader(const Invocation& inv, const Config& config);

// pieces
Json MetricsJson(const TrialMetrics& m);
Json StatsJson(const SolverStats& s);
Json CheckJson(const ConvergenceReport& r);
Json TrialJson(const TrialOutcome& t);
Json DerivedJson(const Derived& d);
Json ScoresJson(const learner::Scores& s);

// whole summaries
Json RunSummary(const Invocation& inv, const Config& config, const LearningRun& run);
Json AblationSummary(const Invocation& inv, const Config& config, const std::vector<TrialOutcome>& rows);
Json CompareSummary(const Invocation& inv, const Config& config, const CompareResult& result);
// modes.json: {"modes": [{frequency_Hz, damping_ratio, shape: {body: {theta_rad, x_m, y_m}},
// strain_energy: {element: fraction}}], "meshes": [...], "task_speed_rpm": [min, max]}
Json ModesSummary(const Invocation& inv, const Config& config, const ModesResult& result);
// table2.md: the ablation beside the paper's Table 2 and the independent implementation's figures (docs/model.md)
std::string AblationMarkdown(const Config& cfg, const std::vector<TrialOutcome>& rows);

// the perturbation batch: what identifies it, and its statistics
struct BatchHeader {
  std::string config_source, config_hash, gearsim_version;
  std::vector<std::string> overrides;
  std::uint64_t seed = 0;
  long cases_requested = 0;
  int learning_trials = 0;
  std::string shard;  // "i/n" for a shard, empty for a whole batch
  PerturbOptions sigma;
};
BatchHeader BatchHeaderOf(const Config& config, std::uint64_t seed, long cases, const std::string& shard);
// the header back from a batch folder's summary.json; throws std::runtime_error
BatchHeader BatchHeaderFromJson(const Json& summary);
Json StatisticsJson(const BatchStatistics& s);
Json BatchSummary(const Invocation& inv, const BatchHeader& header, const BatchStatistics& stats);

}  // namespace gearilc::io
