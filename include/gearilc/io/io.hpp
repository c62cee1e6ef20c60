#pragma once
// Output formats: HDF5 and CSV traces, the JSON summary pieces, and atomic staging so an
// interrupted or failed command never leaves a half-written file behind.

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "gearilc/config/config.hpp"
#include "gearilc/experiments/trial.hpp"

namespace gearilc::io {

using Json = nlohmann::ordered_json;

// files are written under temporary names in the output folder and renamed together by
// Commit(); without Commit() the destructor removes them
class OutputStage {
 public:
  explicit OutputStage(std::string dir);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;
  // temporary path for final file name (relative to the folder)
  std::string Path(const std::string& name);
  void WriteText(const std::string& name, const std::string& text);
  void Commit();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> staged_;  // temp, final
  bool committed_ = false;
};

// a trace to store under a group name
struct NamedTrial {
  std::string group;
  const TrialResult* trial;
};
// an extra 2-D dataset (rows x columns, row-major) with a unit
struct Matrix {
  std::string name, unit;
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;
};

void WriteTraceH5(const std::string& path, const std::vector<NamedTrial>& trials,
                  const std::vector<Matrix>& matrices, const Config& config);
void WriteTraceCsv(const std::string& path, const TrialResult& trial);
void WriteEventsCsv(const std::string& path, const TrialResult& trial);

// summary pieces with stable key names
Json MetricsJson(const TrialMetrics& m);
Json StatsJson(const SolverStats& s);
Json CheckJson(const ConvergenceReport& r);
Json TrialJson(const TrialOutcome& t);
Json DerivedJson(const Derived& d);
Json SummaryHeader(const Config& config, const std::string& command);

}  // namespace gearilc::io
