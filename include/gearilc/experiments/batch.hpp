#pragma once
// Running the perturbation batch: cases spread over worker threads, each finished case
// handed to a CaseStore at once (io/batch_folder.hpp keeps them as a journal in the output
// folder), so an interrupted batch resumes from its finished cases, and shards of one
// batch merge into exactly the statistics of a whole run.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gearilc/experiments/engine.hpp"
#include "gearilc/experiments/perturb.hpp"

namespace gearilc {

// the folders or journals given do not make one batch (bad input, exit 2); other failures
// (an unwritable folder, a corrupt file) are plain std::runtime_error
class BatchMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// where finished cases are kept: read back on resume, written as each case ends
using CaseStore = ItemStore<CaseRecord>;

struct BatchOptions {
  long cases = 100;          // cases 0 .. cases-1 make up the batch
  std::uint64_t seed = 2026;
  int jobs = 1;              // worker threads
  int shard_index = 1;       // this shard runs the cases with case % shard_count == shard_index - 1
  int shard_count = 1;
  // called after each finished case with (done, total, resumed): the progress display
  std::function<void(long, long, long)> on_progress;
  // called from the worker threads for each case run here (not for resumed ones), before the
  // case is stored: what it writes exists for every stored case
  CaseObserver on_case;
};

struct BatchResult {
  std::vector<CaseRecord> records;  // this shard's cases, by index
  long resumed = 0;                 // cases read back from the store
  double wall_s = 0;
};

// the cases of a shard
std::vector<long> ShardCases(long cases, int shard_index, int shard_count);
// the identity every stored case must match: a hash of the resolved config, the seed and
// the gearsim version (builds that differ numerically never resume into one batch)
std::string BatchKey(const std::string& config_hash, std::uint64_t seed, const std::string& version);

// the batch of a learning problem under the perturbation options (its factor spreads)
BatchResult RunBatch(const LearningProblem& problem, const PerturbOptions& perturb, const BatchOptions& options,
                     CaseStore* store);

}  // namespace gearilc
