// The batch is bit-identical across thread counts and shard splits, merge equals a whole
// run, a resumed batch equals an uninterrupted one, and a failing case does not stop it.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "batch_support.hpp"
#include "gearilc/version.hpp"

using namespace gearilc;
using namespace gearilc::testing;
namespace fs = std::filesystem;


TEST_CASE("batch: --jobs 1 and 2 give identical cases and statistics", "[batch]") {
  const Config c = Small();
  TempDir a, b;
  const auto r1 = Run(c, a.str(), 1);
  const auto r2 = Run(c, b.str(), 2);
  REQUIRE(r1.records.size() == 4);
  CHECK(io::CasesCsv(r1.records) == io::CasesCsv(r2.records));
  CHECK(SummaryText(c, r1.records) == SummaryText(c, r2.records));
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
  CHECK(io::CasesCsv(resumed.records) == io::CasesCsv(w.records));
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
  const auto s = ComputeBatchStatistics(r.records, c.learning.trials);
  CHECK(s.failed == failed);
  CHECK(s.completed == 6 - failed);
}

TEST_CASE("the batch key names the config, the seed and the gearsim version", "[batch]") {
  const Config c = Small();
  const std::string k = BatchKey(ConfigHash(c), 7, kVersion);
  CHECK(k == ConfigHash(c) + "-seed-7-gearsim-" + kVersion);
  CHECK(BatchKey(ConfigHash(c), 7, "0.1.0") != k);
}
