// The config's key table: every entry complete, bindings that reach their members and units,
// nested drivetrain paths, and a resolved YAML that names every key.

#include <catch2/catch.hpp>

#include <set>

#include "gearilc/io/config.hpp"
#include "gearilc/io/keys.hpp"
#include "test_support.hpp"

using namespace gearilc;
using namespace gearilc::config;

TEST_CASE("every key has a unique path, a doc line and a provenance", "[keys]") {
  std::set<std::string> paths;
  for (const auto& k : Keys()) {
    INFO(k.path);
    CHECK(paths.insert(k.path).second);
    CHECK_FALSE(k.doc.empty());
    CHECK_FALSE(k.provenance.empty());
    CHECK((k.path.find('.') != std::string::npos || k.kind == Kind::kList));  // a section's key, or a top-level list
    if (k.kind == Kind::kChoice) CHECK(k.choices.size() >= 2);
    for (const auto& f : k.fields) CHECK_FALSE(f.doc.empty());
  }
  CHECK(paths.size() >= 85);
}

TEST_CASE("bindings write and read their own member", "[keys]") {
  // write a distinct value through each binding; reading every other key must not see it
  for (const auto& k : Keys()) {
    if (k.kind != Kind::kNumber) continue;
    INFO(k.path);
    Config c = testing::Nominal();
    const Config before = c;
    k.set(c, 0, Value(123.25));
    CHECK(std::get<double>(k.get(c, 0)) == 123.25);
    int changed = 0;
    for (const auto& other : Keys())
      if (other.kind == Kind::kNumber && other.get(c, 0) != other.get(before, 0)) ++changed;
    CHECK(changed == 1);
  }
}

TEST_CASE("the bindings hold members in SI units: the file's units converted", "[keys]") {
  CHECK(ToMember(Conversion::kMicro, 150.0) == 150.0 * 1e-6);
  CHECK(ToMember(Conversion::kMilli, 3.0) == 3.0e-3);
  CHECK(ToMember(Conversion::kDegree, 180.0) == Approx(3.141592653589793));
  CHECK(ToMember(Conversion::kRpm, 60.0) == Approx(2 * 3.141592653589793));
  for (auto c : {Conversion::kMicro, Conversion::kMilli, Conversion::kDegree, Conversion::kRpm})
    CHECK(ToFile(c, ToMember(c, 17.5)) == Approx(17.5).epsilon(1e-15));
  const Config n = testing::Nominal();
  CHECK(std::get<double>(FindKey("contact.half_backlash_um")->get(n, 0)) == Approx(150e-6));
  CHECK(std::get<double>(FindKey("task.high_speed_rpm")->get(n, 0)) == Approx(104.7197551));
}

TEST_CASE("aliases resolve to their key; unknown paths do not resolve", "[keys]") {
  REQUIRE(FindKey("learning.noise_um") != nullptr);
  CHECK(FindKey("learning.noise_um")->path == "measurement.noise_um");
  CHECK(FindKey("stiffness.harmonics[].order") != nullptr);
  CHECK(FindKey("gear.no_such_key") == nullptr);
}

TEST_CASE("the resolved YAML names every key that matters, and only those", "[keys]") {
  const Config nominal = testing::Nominal();
  const std::string y = ToYaml(nominal);
  for (const auto& k : Keys()) {
    INFO(k.path);
    const bool written = y.find(" " + k.Name() + ":") != std::string::npos ||
                         y.find("\n" + k.Name() + ":") != std::string::npos || y.find(k.Name() + ":") == 0;
    if (k.Applies(nominal, 0)) CHECK(written);
  }
  // the three-stage task writes its stages and not the constant speed; the constant task
  // the reverse, and the hash follows what matters only
  CHECK(y.find(" speed_rpm:") == std::string::npos);
  CHECK(y.find("face_width_mm") == std::string::npos);
  Config constant = nominal;
  constant.task.profile = SpeedProfile::kConstant;
  constant.task.speed_rad_per_s = 50.0;
  const std::string yc = ToYaml(constant);
  CHECK(yc.find("high_speed_rpm") == std::string::npos);
  CHECK(yc.find(" speed_rpm:") != std::string::npos);
  Config unused = nominal;
  unused.task.speed_rad_per_s = 77.0;  // does not matter to the three-stage task
  CHECK(ConfigHash(unused) == ConfigHash(nominal));
}

TEST_CASE("one key-path parser: list indices, a drivetrain mesh's nested keys, and refusals", "[keys]") {
  const auto p = ParseKeyPath("drivetrain.meshes[1].stiffness.harmonics[0].phase_rad");
  REQUIRE(p);
  CHECK(p->table_path == "drivetrain.meshes[].stiffness.harmonics[].phase_rad");
  CHECK(p->indices == std::vector<std::size_t>{1, 0});
  CHECK_FALSE(ParseKeyPath("stiffness.harmonics[1.phase_rad"));
  CHECK_FALSE(ParseKeyPath("stiffness.harmonics[x].phase_rad"));
  CHECK_FALSE(ParseKeyPath("stiffness.harmonics[].phase_rad"));
  // the nested key is the section's key, and its value the mesh's
  REQUIRE(NumericKeyAt("drivetrain.meshes[1].stiffness.harmonics[0].phase_rad") != nullptr);
  CHECK(NumericKeyAt("drivetrain.meshes[1].stiffness.harmonics[0].phase_rad")->path == "stiffness.harmonics[].phase_rad");
  CHECK(NumericKeyAt("drivetrain.meshes[0].geometry.inertia_pinion_kg_m2") == nullptr);
  const Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage.yaml"));
  CHECK(FileValue(c, "drivetrain.meshes[1].stiffness.harmonics[0].phase_rad") == Approx(0.5));
  CHECK(FileValue(c, "drivetrain.meshes[1].geometry.module_mm") == Approx(4.0));
  CHECK(FileValue(c, "drivetrain.bodies[4].inertia_kg_m2") == Approx(0.6));
  CHECK_FALSE(FileValue(c, "drivetrain.meshes[2].geometry.module_mm"));
  CHECK(FileValue(testing::Nominal(), "stiffness.harmonics[1].phase_rad") == Approx(-0.025));
}
