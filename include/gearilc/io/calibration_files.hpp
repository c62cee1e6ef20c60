#pragma once
// The files of a calibration: the evaluation journal (evaluations.jsonl: a key line, then one
// evaluation per line, appended and flushed as each ends, so an interrupted fit resumes),
// calibrated.yaml (the resolved config with the fitted values, each with a provenance
// comment) and summary.json.

#include <map>
#include <string>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/calibrate.hpp"
#include "gearilc/io/summary_json.hpp"

namespace gearilc::io {

std::string CalibrationKey(const std::string& config_hash, const CalibrationSpec& spec, const std::string& version);

class EvaluationJournal : public EvaluationStore {
 public:
  // reads what is there (a truncated last line is dropped); BatchMismatch for another fit's
  EvaluationJournal(std::string path, std::string key);
  ~EvaluationJournal() override;
  std::optional<Evaluation> Find(const std::vector<double>& x) override;
  void Save(const Evaluation& e) override;
  std::size_t loaded() const { return loaded_; }

 private:
  std::string path_, key_;
  std::map<std::string, Evaluation> known_;  // by the bits of x
  std::size_t loaded_ = 0;
  bool fresh_ = true;
  std::FILE* out_ = nullptr;
  void Open();
};

Json CalibrationSummary(const Json& header, const CalibrationSpec& spec, const CalibrationResult& r, double wall_s);
// the resolved YAML of the fitted config, each fitted key's line with a comment
std::string CalibratedYaml(const Config& fitted, const CalibrationSpec& spec, const CalibrationResult& r);

}  // namespace gearilc::io
