// The embedded reference figures are data/reference.json, and name every case gearsim
// compares with.

#include <catch2/catch.hpp>

#include <fstream>

#include "gearilc/experiments/ablate.hpp"
#include "gearilc/io/reference.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the embedded reference is the data file", "[io][reference]") {
  std::ifstream in(testing::SourcePath("data/reference.json"));
  const auto file = nlohmann::ordered_json::parse(in);
  CHECK(file == io::Reference());
}

TEST_CASE("every ablation case has its paper row and its conventions figures", "[io][reference]") {
  for (const auto& c : AblationCases()) {
    INFO(c.key);
    const auto& p = io::PaperTable2(c.key);
    REQUIRE(p.is_object());
    for (const char* m : {"dte_ac_rms_um", "mesh_force_ac_rms_kN", "contact_loss_pct", "reengagements"})
      CHECK(p.contains(m));
    CHECK_FALSE(io::ConventionsTable2(c.key).empty());
  }
  CHECK(io::PaperTable2("full")["dte_ac_rms_um"] == 19.42);
  CHECK(io::PaperTable2("pid")["reengagements"] == 28);
  CHECK(io::PaperTable2("nonsense").is_null());
}
