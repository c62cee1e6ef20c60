// The batch is bit-identical across thread counts and shard splits, merge equals a whole
// run, a resumed batch equals an uninterrupted one, and a failing case does not stop it.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "gearilc/experiments/batch.hpp"
#include "test_support.hpp"

using namespace gearilc;
namespace fs = std::filesystem;

namespace {

// a small batch: 2 learning trials per case keeps a case near 0.2 s
Config Small() {
  Config c = testing::Nominal();
  c.learning.trials = 2;
  return c;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("gearsim_batch_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string str(const std::string& sub = "") const { return (path / sub).string(); }
  static inline int counter = 0;
};

BatchResult Run(const Config& c, const std::string& out, int jobs, int shard = 1, int shards = 1, long cases = 4) {
  BatchOptions o;
  o.cases = cases;
  o.seed = 7;
  o.jobs = jobs;
  o.shard_index = shard;
  o.shard_count = shards;
  o.out = out;
  return RunBatch(c, o);
}

std::string SummaryText(const Config& c, const std::vector<CaseRecord>& r, long cases = 4) {
  return BatchSummary(c, "cfg", 7, cases, r, "").dump(2);
}

void WriteSummary(const Config& c, const std::string& dir, const BatchResult& r, const std::string& shard) {
  std::ofstream(fs::path(dir) / "summary.json") << BatchSummary(c, "cfg", 7, 4, r.records, shard).dump(2);
}

}  // namespace

TEST_CASE("batch: --jobs 1 and 2 give identical cases and statistics", "[batch]") {
  const Config c = Small();
  TempDir a, b;
  const auto r1 = Run(c, a.str(), 1);
  const auto r2 = Run(c, b.str(), 2);
  REQUIRE(r1.records.size() == 4);
  CHECK(CasesCsv(r1.records) == CasesCsv(r2.records));
  CHECK(SummaryText(c, r1.records) == SummaryText(c, r2.records));
}

TEST_CASE("batch: shards merge into exactly the whole run", "[batch]") {
  const Config c = Small();
  TempDir whole, s1, s2, t1, t2, t3;
  const auto w = Run(c, whole.str(), 2);
  WriteSummary(c, whole.str(), w, "");
  // two different splits: 1/2 + 2/2, and 1/3 + 2/3 + 3/3
  const auto a1 = Run(c, s1.str(), 1, 1, 2), a2 = Run(c, s2.str(), 1, 2, 2);
  WriteSummary(c, s1.str(), a1, "1/2");
  WriteSummary(c, s2.str(), a2, "2/2");
  const auto m2 = MergeFolders({s1.str(), s2.str()});
  const auto b1 = Run(c, t1.str(), 1, 1, 3), b2 = Run(c, t2.str(), 2, 2, 3), b3 = Run(c, t3.str(), 1, 3, 3);
  WriteSummary(c, t1.str(), b1, "1/3");
  WriteSummary(c, t2.str(), b2, "2/3");
  WriteSummary(c, t3.str(), b3, "3/3");
  const auto m3 = MergeFolders({t3.str(), t1.str(), t2.str()});
  const std::string expect = BatchSummary(c, "cfg", 7, 4, w.records, "").dump(2);
  CHECK(m2.summary.dump(2) == expect);
  CHECK(m3.summary.dump(2) == expect);
  CHECK(CasesCsv(m2.records) == CasesCsv(w.records));
  // overlapping folders (a shard and the whole run: the same cases, other wall times) merge too
  CHECK(MergeFolders({s1.str(), whole.str()}).summary.dump(2) == expect);
  // a missing shard is an error, not a smaller batch
  CHECK_THROWS_WITH(MergeFolders({s1.str()}), Catch::Contains("missing"));
  CHECK_THROWS_AS(MergeFolders({s1.str()}), BatchMismatch);
}

TEST_CASE("batch: a resumed batch equals an uninterrupted one", "[batch]") {
  const Config c = Small();
  TempDir whole, part;
  const auto w = Run(c, whole.str(), 2);
  // an interrupted run: two cases finished, one temporary file left half-written
  Run(c, part.str(), 1, 1, 1, 4);
  fs::remove(part.str("cases/case_000001.json"));
  fs::remove(part.str("cases/case_000003.json"));
  std::ofstream(part.str("cases/case_000003.json.tmp123")) << "{ half";
  const auto resumed = Run(c, part.str(), 2);
  CHECK(resumed.resumed == 2);
  REQUIRE(resumed.records.size() == 4);  // none lost, none twice
  CHECK(CasesCsv(resumed.records) == CasesCsv(w.records));
  CHECK(SummaryText(c, resumed.records) == SummaryText(c, w.records));
  // a journal from another batch is refused
  Config other = c;
  other.learning.q_f = 0.97;
  CHECK_THROWS_WITH(Run(other, part.str(), 1), Catch::Contains("another batch"));
}

TEST_CASE("batch: a failing case is recorded and the batch goes on", "[batch]") {
  Config c = Small();
  c.numerics.max_events = 100;   // an event budget some sampled plants exceed ...
  c.perturb.sigma_damping = 0.8;  // ... with a wide spread of contact damping
  TempDir d;
  const auto r = Run(c, d.str(), 2, 1, 1, 6);
  REQUIRE(r.records.size() == 6);
  long failed = 0;
  for (const auto& rec : r.records) {
    if (rec.failed) {
      ++failed;
      CHECK(rec.failure.find("event budget") != std::string::npos);
      CHECK(rec.failure.find("at t = ") != std::string::npos);
    }
  }
  CHECK(failed >= 1);
  CHECK(failed < 6);
  const auto s = BatchStatistics(r.records, c.learning.trials);
  CHECK(s["failed"] == failed);
  CHECK(s["completed"] == 6 - failed);
}
