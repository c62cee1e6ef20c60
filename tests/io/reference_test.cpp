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

TEST_CASE("the paper's Figure 12 histogram as its text gives it", "[io][reference]") {
  // Sec. 3.6: "Iteration 5 is selected 30 times, iteration 7 is selected 21 times, iteration 6
  // is selected 15 times, and iteration 4 is selected 13 times" (it was read as 4, 5, 6, 7)
  const auto& h = io::Reference()["paper"]["section_3_6"]["selected_trial_histogram"];
  CHECK(h.size() == 4);
  CHECK(h["5"] == 30);
  CHECK(h["7"] == 21);
  CHECK(h["6"] == 15);
  CHECK(h["4"] == 13);
}
