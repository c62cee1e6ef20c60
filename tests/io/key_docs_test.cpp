// docs/config.md and docs/gearsim.schema.json are generated from the key table: the
// committed files must be what the table makes today.

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "gearilc/io/key_docs.hpp"
#include "gearilc/io/keys.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {
std::string Read(const std::string& rel) {
  std::ifstream in(testing::SourcePath(rel));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("docs/config.md is the table's page (regenerate: gearsim keys --markdown)", "[docs]") {
  CHECK(Read("docs/config.md") == config::KeysMarkdown());
}

TEST_CASE("docs/gearsim.schema.json is the table's schema (regenerate: gearsim keys --schema)", "[docs]") {
  CHECK(Read("docs/gearsim.schema.json") == config::KeysJsonSchema());
}

TEST_CASE("the schema knows every key, its type and its required ones", "[docs]") {
  const auto s = nlohmann::json::parse(config::KeysJsonSchema());
  for (const auto& k : config::Keys()) {
    const auto dot = k.path.find('.');
    // a section's key, or a top-level list (actuators) that is a property of the root itself
    const auto& prop = dot == std::string::npos ? s["properties"][k.path]
                                                : s["properties"][k.path.substr(0, dot)]["properties"][k.path.substr(dot + 1)];
    INFO(k.path);
    REQUIRE(prop.is_object());
    if (k.kind == config::Kind::kNumber) CHECK(prop["type"] == "number");
    if (k.kind == config::Kind::kInteger) CHECK(prop["type"] == "integer");
  }
  CHECK(s["properties"]["contact"]["properties"]["half_backlash_um"]["minimum"] == 0.0);
  const auto& req = s["properties"]["load"]["required"];
  CHECK(std::find(req.begin(), req.end(), "static_N") != req.end());
}
