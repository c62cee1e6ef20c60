// The batch folder: journal entries round-trip exactly, and shard folders merge into
// exactly the whole run (two different splits, overlapping folders), a missing shard is an
// error.

#include <catch2/catch.hpp>

#include "../experiments/batch_support.hpp"

using namespace gearilc;
using namespace gearilc::testing;

namespace {
io::MergedBatch Merge(const std::vector<std::string>& dirs) { return io::MergeFolders(dirs, {"merge", {}}); }
std::string Text(io::MergedBatch m) {
  m.summary.erase("invocation");
  return m.summary.dump(2);
}
}  // namespace

TEST_CASE("a case record round-trips exactly through its JSON", "[perturb]") {
  CaseRecord r;
  r.index = 42;
  r.draw.factor = {1.0 / 3.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
  r.draw.noise_um = 0.123456789012345678;
  r.baseline.dte_ac_rms_um = 19.664771234567891;
  r.dte_suppression_pct = -0.1;
  r.selected_trial = 5;
  r.failed = true;
  r.failure = "chattering \"quoted\" at t = 0.5";
  const CaseRecord back = io::CaseFromJson(io::CaseToJson(r));
  CHECK(io::CaseToJson(back).dump() == io::CaseToJson(r).dump());
  CHECK(back.draw.factor[0] == r.draw.factor[0]);
  CHECK(back.baseline.dte_ac_rms_um == r.baseline.dte_ac_rms_um);
  CHECK(io::CasesCsv({r}).find("\"chattering \"\"quoted\"\" at t = 0.5\"") != std::string::npos);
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
  const auto m2 = Merge({s1.str(), s2.str()});
  const auto b1 = Run(c, t1.str(), 1, 1, 3), b2 = Run(c, t2.str(), 2, 2, 3), b3 = Run(c, t3.str(), 1, 3, 3);
  WriteSummary(c, t1.str(), b1, "1/3");
  WriteSummary(c, t2.str(), b2, "2/3");
  WriteSummary(c, t3.str(), b3, "3/3");
  const auto m3 = Merge({t3.str(), t1.str(), t2.str()});
  const std::string expect = SummaryText(c, w.records);
  CHECK(Text(m2) == expect);
  CHECK(Text(m3) == expect);
  CHECK(io::CasesCsv(m2.records) == io::CasesCsv(w.records));
  // overlapping folders (a shard and the whole run: the same cases, other wall times) merge too
  CHECK(Text(Merge({s1.str(), whole.str()})) == expect);
  // a missing shard is an error, not a smaller batch
  CHECK_THROWS_WITH(Merge({s1.str()}), Catch::Contains("missing"));
  CHECK_THROWS_AS(Merge({s1.str()}), BatchMismatch);
}

