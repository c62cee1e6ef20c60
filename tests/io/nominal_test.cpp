// The built-in nominal case is configs/nominal.yaml itself: the same text, so the same
// config and the same hash, whether read from the file, from the binary or from stdin.

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "gearilc/io/nominal.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the built-in nominal case is configs/nominal.yaml, byte for byte", "[config][nominal]") {
  std::ifstream in(testing::SourcePath("configs/nominal.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  REQUIRE(!ss.str().empty());
  CHECK(NominalConfigText() == ss.str());
  CHECK(NominalConfigText().find("# ") != std::string::npos);  // the comments come along
}

TEST_CASE("the built-in nominal case loads to the file's config", "[config][nominal]") {
  const Config file = testing::Nominal();
  const Config built_in = LoadNominalConfig();
  CHECK(ConfigHash(built_in) == ConfigHash(file));
  CHECK(built_in.source == kNominalSourceName);
  // overrides apply as to a file, with the same messages
  const Config hot = LoadNominalConfig({"task.horizon_s=3"});
  CHECK(hot.task.horizon_s == 3.0);
  try {
    LoadNominalConfig({"contact.half_backlash_um=-1"});
    FAIL("a bad override was accepted");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("--set contact.half_backlash_um=-1") != std::string::npos);
  }
}

TEST_CASE("a config file that does not exist gets a hint", "[config][nominal]") {
  try {
    LoadConfig("no/such/dir/nominal.yaml");
    FAIL("a missing file was read");
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    CHECK(what.find("no/such/dir/nominal.yaml: cannot open") == 0);
    CHECK(what.find("no such file") != std::string::npos);
    CHECK(what.find("gearsim config") != std::string::npos);
  }
}
