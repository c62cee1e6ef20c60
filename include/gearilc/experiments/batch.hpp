#pragma once
// Running the perturbation batch: cases spread over worker threads, each finished case
// journaled to DIR/cases/case_NNNNNN.json (written under a temporary name, then renamed),
// so an interrupted batch resumes from its finished cases, and shards of one batch merge
// into exactly the summary of a whole run.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gearilc/experiments/perturb.hpp"

namespace gearilc {

// the folders or journals given do not make one batch (bad input, exit 2); other failures
// (an unwritable folder, a corrupt file) are plain std::runtime_error
class BatchMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BatchOptions {
  long cases = 100;          // cases 0 .. cases-1 make up the batch
  std::uint64_t seed = 2026;
  int jobs = 1;              // worker threads
  int shard_index = 1;       // this shard runs the cases with case % shard_count == shard_index - 1
  int shard_count = 1;
  std::string out;           // output folder (journal, cases.csv, summary.json)
  // called after each finished case with (done, total, resumed): the progress display
  std::function<void(long, long, long)> on_progress;
};

struct BatchResult {
  std::vector<CaseRecord> records;  // this shard's cases, by index
  long resumed = 0;                 // cases read back from the journal
  double wall_s = 0;
};

// the cases of a shard
std::vector<long> ShardCases(long cases, int shard_index, int shard_count);
// the identity a journal entry must match: a hash of the resolved config and the seed
std::string BatchKey(const Config& config, std::uint64_t seed);

BatchResult RunBatch(const Config& config, const BatchOptions& options);

// the summary.json of a set of cases (what merge and a whole run both write)
nlohmann::ordered_json BatchSummary(const Config& config, const std::string& config_source,
                                    std::uint64_t seed, long cases_requested,
                                    const std::vector<CaseRecord>& records, const std::string& shard);
std::string CasesCsv(const std::vector<CaseRecord>& records);

// read the journal of an output folder; throws std::runtime_error
std::vector<CaseRecord> ReadJournal(const std::string& dir, const std::string& expected_key);

// shards of one batch combined: the whole-run summary and every record, by index.
// Throws std::runtime_error when the folders belong to different batches, disagree on a
// case, or leave cases missing.
struct MergedBatch {
  nlohmann::ordered_json summary;
  std::vector<CaseRecord> records;
  std::string key;
};
MergedBatch MergeFolders(const std::vector<std::string>& dirs);
std::string JournalEntry(const std::string& key, const CaseRecord& r);

}  // namespace gearilc
