// The sensitivity folder's files: indices.csv's columns (S2 against every other factor, a
// factor's own cell empty), an output without indices left out of it and explained in the
// summary, samples.csv's output columns the same names as the indices' metrics.

#include <catch2/catch.hpp>

#include <sstream>

#include "gearilc/io/sensitivity_folder.hpp"
#include "gearilc/io/sweep_folder.hpp"

using namespace gearilc;

namespace {

SensitivityDesign TwoFactors(bool second) {
  SensitivityDesign d;
  d.params = {{"contact.half_backlash_um", 100, 200, false, false}, {"contact.damping_N_s_per_m", 3000, 7000, true, false}};
  d.samples = 4;
  d.second_order = second;
  return d;
}

OutputIndices Some(const std::string& metric) {
  OutputIndices o;
  o.metric = metric;
  o.blocks_used = 4;
  o.sobol.S1 = {0.25, 0.5};
  o.sobol.S1_conf = {0.01, 0.02};
  o.sobol.ST = {0.3, 0.6};
  o.sobol.ST_conf = {0.03, 0.04};
  o.sobol.S2 = {{0, 0.125}, {0.125, 0}};
  o.sobol.S2_conf = {{0, 0.0625}, {0.0625, 0}};
  return o;
}

std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("indices.csv: a row per output and factor, S2 against the others", "[sensitivity_folder]") {
  OutputIndices none;
  none.metric = "reengagements";
  none.defined = false;
  none.reason = "constant over the samples (no variance to apportion)";
  const std::vector<OutputIndices> all = {Some("dte_ac_rms_um"), none};
  const auto first = Lines(io::IndicesCsv(TwoFactors(false), all));
  REQUIRE(first.size() == 3);
  CHECK(first[0] == "metric,key,S1,S1_conf,ST,ST_conf");
  CHECK(first[1] == "dte_ac_rms_um,contact.half_backlash_um,0.25,0.01,0.29999999999999999,0.029999999999999999");
  const auto second = Lines(io::IndicesCsv(TwoFactors(true), all));
  CHECK(second[0] ==
        "metric,key,S1,S1_conf,ST,ST_conf,S2:contact.half_backlash_um,S2:contact.damping_N_s_per_m,"
        "S2_conf:contact.half_backlash_um,S2_conf:contact.damping_N_s_per_m");
  CHECK(second[1].find(",,0.125,,0.0625") != std::string::npos);
  CHECK(second[2].find(",0.125,,0.0625,") != std::string::npos);
  const io::Json j = io::SensitivityJson(TwoFactors(true), all);
  CHECK(j.at("design").at("rows") == 24);
  CHECK(j.at("design").at("params")[1].at("log") == true);
  CHECK(j.at("outputs")[1].at("defined") == false);
  CHECK(j.at("outputs")[1].at("reason") == none.reason);
  CHECK(j.at("outputs")[0].at("factors")[0].at("S2").at("contact.damping_N_s_per_m") == 0.125);
  CHECK_FALSE(j.at("outputs")[0].at("factors")[0].at("S2").contains("contact.half_backlash_um"));
}

TEST_CASE("samples.csv names its outputs as the indices do, and the design survives the summary", "[sensitivity_folder]") {
  SweepSpec spec;
  spec.design = TwoFactors(false);
  for (const auto& p : spec.design->params) spec.axes.push_back({p.key, {}, false});
  SweepPoint p;
  p.values = spec.ValuesAt(0);
  p.metrics.meshes.push_back({"stage1", TrialMetrics{}});
  const auto lines = Lines(io::SamplesCsv(spec, {p}));
  std::string want = "sample,contact.half_backlash_um,contact.damping_N_s_per_m";
  for (const auto& n : OutputsOf(spec, {p}).names) want += "," + n;
  CHECK(lines[0] == want + ",failure");
  const SweepSpec back = io::SweepSpecFromJson(io::SweepSpecToJson(spec));
  REQUIRE(back.design);
  CHECK(back.Points() == 16);
  CHECK(back.ValuesAt(17) == spec.ValuesAt(17));
  CHECK(io::SweepKey("h", back, "v") == io::SweepKey("h", spec, "v"));
  SweepSpec other = spec;
  other.design->samples = 8;
  CHECK(io::SweepKey("h", other, "v") != io::SweepKey("h", spec, "v"));
}
