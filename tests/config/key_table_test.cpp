// The key vocabulary alone, with no table of gearsim's: conversions that invert, ranges
// and their sentences, the side a sanity bound names, key paths.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "gearilc/config/key_table.hpp"

using namespace gearilc::config;

TEST_CASE("key_table: unit conversions invert and go the way the units say", "[keys]") {
  CHECK(ToMember(Conversion::kMicro, 150.0) == 150.0 * 1e-6);
  CHECK(ToMember(Conversion::kMilli, 3.0) == 3.0e-3);
  CHECK(ToMember(Conversion::kGiga, 2.0) == 2.0e9);
  CHECK(ToMember(Conversion::kDegree, 180.0) == Approx(3.141592653589793));
  CHECK(ToMember(Conversion::kRpm, 60.0) == Approx(2 * 3.141592653589793));
  for (auto c : {Conversion::kMicro, Conversion::kMilli, Conversion::kDegree, Conversion::kRpm, Conversion::kGiga})
    CHECK(ToFile(c, ToMember(c, 17.5)) == Approx(17.5).epsilon(1e-15));
  CHECK(std::string(MemberUnit(Conversion::kRpm)) == "rad/s");
}

TEST_CASE("key_table: ranges describe themselves the way the messages say", "[keys]") {
  CHECK(Range{0, std::numeric_limits<double>::infinity(), true, false}.Describe() == "must be positive");
  CHECK(Range{0, std::numeric_limits<double>::infinity()}.Describe() == "must be >= 0");
  CHECK(Range{0, 1, true, false}.Describe() == "must lie in (0, 1]");
  CHECK_FALSE(Range{}.Contains(std::numeric_limits<double>::infinity()));
  CHECK_FALSE(Range{0, 1}.Contains(std::nan("")));
  CHECK(Range{0, 1}.Contains(1.0));
  CHECK_FALSE(Range{0, 1, false, true}.Contains(1.0));
}

TEST_CASE("key_table: a range message names its symbol, and past a sanity bound the side that failed", "[keys]") {
  KeySpec k;
  k.path = "contact.half_backlash_um";
  k.symbol = "b_half";
  k.range = Range{1e-3, 1e4};
  k.sanity_note = "a sanity bound: 10 mm";
  k.sanity_note_low = "a sanity bound: 1 nm";
  CHECK(RangeMessage(k, 2e4) == "b_half must be <= 10000 (a sanity bound: 10 mm)");
  CHECK(RangeMessage(k, 1e-4) == "b_half must be >= 0.001 (a sanity bound: 1 nm)");
  // zero or less for a positive quantity says so, not the sanity bound
  CHECK(RangeMessage(k, -1.0) == "b_half must be positive");
  CHECK_FALSE(RangeProblem(k, 150.0));
  CHECK(RangeProblem(k, 2e4) == RangeMessage(k, 2e4));
  k.kind = Kind::kChoice;  // a choice has no numeric range
  CHECK_FALSE(RangeProblem(k, 2e4));
  CHECK(k.Name() == "half_backlash_um");
}

TEST_CASE("key_table: one key-path parser, with list indices and refusals", "[keys]") {
  const auto p = ParseKeyPath("drivetrain.meshes[1].stiffness.harmonics[0].phase_rad");
  REQUIRE(p);
  CHECK(p->table_path == "drivetrain.meshes[].stiffness.harmonics[].phase_rad");
  CHECK(p->indices == std::vector<std::size_t>{1, 0});
  const auto plain = ParseKeyPath("contact.half_backlash_um");
  REQUIRE(plain);
  CHECK(plain->table_path == "contact.half_backlash_um");
  CHECK(plain->indices.empty());
  CHECK_FALSE(ParseKeyPath("stiffness.harmonics[1.phase_rad"));
  CHECK_FALSE(ParseKeyPath("stiffness.harmonics[x].phase_rad"));
  CHECK_FALSE(ParseKeyPath("stiffness.harmonics[].phase_rad"));
  CHECK_FALSE(ParseKeyPath("stiffness.harmonics[1234567890].phase_rad"));  // more than 9 digits
}
