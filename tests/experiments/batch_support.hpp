#pragma once
// Shared by the batch tests: a small batch config, temporary folders, a batch run into a
// folder journal, and summaries compared without their invocation (command line, time).

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "gearilc/experiments/batch.hpp"
#include "gearilc/io/batch_folder.hpp"
#include "gearilc/version.hpp"
#include "test_support.hpp"

namespace gearilc::testing {

// a small batch: 2 learning trials per case keeps a case near 0.2 s
inline Config Small() {
  Config c = Nominal();
  c.learning.trials = 2;
  return c;
}

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("gearsim_batch_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string str(const std::string& sub = "") const { return (path / sub).string(); }
  static inline int counter = 0;
};

inline BatchResult Run(const Config& c, const std::string& out, int jobs, int shard = 1, int shards = 1,
                       long cases = 4) {
  BatchOptions o;
  o.cases = cases;
  o.seed = 7;
  o.jobs = jobs;
  o.shard_index = shard;
  o.shard_count = shards;
  io::FolderJournal journal(out, BatchKey(ConfigHash(c), o.seed, kVersion));
  return RunBatch(c, c.perturb, o, &journal);
}

// the summary of a set of cases without the invocation block (which names the time)
inline std::string SummaryText(const Config& c, const std::vector<CaseRecord>& r, long cases = 4,
                               const std::string& shard = "") {
  auto j = io::BatchSummary({"perturb", {}}, io::BatchHeaderOf(c, 7, cases, shard),
                            ComputeBatchStatistics(r, c.learning.trials));
  j.erase("invocation");
  return j.dump(2);
}

inline void WriteSummary(const Config& c, const std::string& dir, const BatchResult& r, const std::string& shard) {
  std::ofstream(std::filesystem::path(dir) / "summary.json") << SummaryText(c, r.records, 4, shard);
}

}  // namespace gearilc::testing
