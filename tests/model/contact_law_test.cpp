// The contact laws against the paper's reference form (mesh::UnilateralContact, Eq. 11-14)
// and the two-sided linear law's closed form, on random states; the registry.

#include <catch2/catch.hpp>

#include <random>

#include "gearilc/io/config.hpp"
#include "gearilc/model/contact_law.hpp"
#include "gearilc/model/mesh.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the unilateral law in a consistent mode equals Eq. 11-14 with sign tests", "[contact_law]") {
  const UnilateralContact law;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> gap(-300e-6, 300e-6), rate(-0.5, 0.5), k(1e8, 3e8);
  const double b = 150e-6, c = 4783.0;
  int in_contact = 0, clipped = 0;
  for (int i = 0; i < 20000; ++i) {
    const double xg = gap(rng), xr = rate(rng), kt = k(rng);
    const auto ref = mesh::UnilateralContact(xg, xr, b, kt, c, 0.0);
    if (ref.I_c == 0) continue;
    ++in_contact;
    double trial = 0.0;
    // the mode the plant would be in: the flank of the gap, clipped when the trial force is tensile
    law.Force(ref.s_c, false, xg, xr, kt, b, c, &trial);
    const bool clip = trial < 0.0;
    clipped += clip;
    const double F = law.Force(ref.s_c, clip, xg, xr, kt, b, c, &trial);
    CHECK(F == Approx(ref.F_mesh_N).margin(1e-9));
    CHECK(trial == Approx(ref.trial_force_N).margin(1e-9));
  }
  CHECK(in_contact > 5000);
  CHECK(clipped > 100);  // the clip was exercised
  CHECK(law.HasDeadZone(0.0));
  CHECK(law.Clips());
}

TEST_CASE("the linear law is k_t (x_gap - s b) + c x_gap_dot on either flank, never clipped", "[contact_law]") {
  const LinearContact law;
  double trial = 1.0;
  CHECK(law.Force(+1, false, 200e-6, 0.1, 2e8, 150e-6, 1000, &trial) == Approx(2e8 * 50e-6 + 100));
  CHECK(trial == 0.0);
  CHECK(law.Force(-1, false, -200e-6, -0.1, 2e8, 150e-6, 1000, &trial) == Approx(-2e8 * 50e-6 - 100));
  // a tensile force is kept: the two-sided law pulls
  CHECK(law.Force(+1, true, 160e-6, -1.0, 2e8, 150e-6, 1000, &trial) == Approx(2e8 * 10e-6 - 1000));
  CHECK_FALSE(law.Clips());
  CHECK_FALSE(law.HasDeadZone(0.0));
  CHECK(law.HasDeadZone(1e-6));
}

TEST_CASE("the registry names every law, and the config accepts only those", "[contact_law]") {
  CHECK(ContactLawNames() == std::vector<std::string>{"unilateral", "linear"});
  CHECK(std::string(MakeContactLaw("linear")->name()) == "linear");
  CHECK_THROWS_AS(MakeContactLaw("sticky"), std::invalid_argument);
  Config c = testing::Nominal();
  c.gear.contact_law = "sticky";
  REQUIRE(c.Check().has_value());
  CHECK(c.Check()->key == "contact.law");
}
