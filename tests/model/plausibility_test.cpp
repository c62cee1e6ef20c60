// Plausibility: the derived quantities against closed forms, and each warning on the unit
// slip it is there to catch.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/io/nominal.hpp"
#include "gearilc/model/plausibility.hpp"

using namespace gearilc;

namespace {
PlausibilityReport Of(const std::vector<std::string>& sets) {
  const Config c = LoadNominalConfig(sets);
  return CheckPlausibility(ApplyTerms(c.gear, c.terms), c.task);
}
bool Has(const PlausibilityReport& r, const std::string& rule) {
  for (const auto& w : r.warnings)
    if (w.rule == rule) return true;
  return false;
}
}  // namespace

TEST_CASE("the nominal pair: f_n, damping ratio, deflection and mesh frequencies by hand, no warning", "[plausibility]") {
  const auto r = Of({});
  // by hand from configs/nominal.yaml: m = 3 mm, Z = 25/50, 20 deg, J = 0.0280625/0.11225 kg m2
  const double rp = 3e-3 * 25 / 2 * std::cos(20 * M_PI / 180), rg = 3e-3 * 50 / 2 * std::cos(20 * M_PI / 180);
  const double m = 0.0280625 * 0.11225 / (0.0280625 * rg * rg + 0.11225 * rp * rp);
  CHECK(r.equivalent_mass_kg == Approx(m).epsilon(1e-12));
  CHECK(r.natural_frequency_Hz == Approx(std::sqrt(2.5e8 / m) / (2 * M_PI)).epsilon(1e-12));
  CHECK(r.damping_ratio == Approx(4783.0 / (2 * std::sqrt(2.5e8 * m))).epsilon(1e-12));
  CHECK(r.static_deflection_um == Approx(2500.0 / 2.5e8 * 1e6).epsilon(1e-12));
  // the three-stage task peaks at 1000 rpm: 25 teeth x 1000/60 rev/s
  CHECK(r.mesh_frequency_max_Hz == Approx(25 * 1000.0 / 60).epsilon(1e-9));
  CHECK(r.mesh_frequency_min_Hz == 0.0);
  CHECK(r.warnings.empty());
  CHECK_THAT(r.Brief(), Catch::Contains("(below f_n)"));
}

TEST_CASE("each unit slip gets its warning, naming the key", "[plausibility]") {
  // metres typed as um
  const auto b = Of({"contact.half_backlash_um=0.00015"});
  REQUIRE(Has(b, "backlash_tiny"));
  CHECK(b.warnings.front().key == "contact.half_backlash_um");
  // a backlash smaller than the static deflection (10 um)
  CHECK(Has(Of({"contact.half_backlash_um=5"}), "deflection_vs_backlash"));
  // damping typed in N s/mm (x 1000)
  CHECK(Has(Of({"contact.damping_N_s_per_m=4783000"}), "damping_ratio"));
  // inertias in kg mm2 typed as kg m2 (x 1e6): f_n falls to under a hertz
  const auto soft = Of({"gear.inertia_pinion_kg_m2=28062.5", "gear.inertia_gear_kg_m2=112250"});
  CHECK(Has(soft, "natural_frequency"));
  CHECK(soft.natural_frequency_Hz < 50);
  // a nearly unloaded mesh
  CHECK(Has(Of({"load.static_N=1e-4"}), "deflection_tiny"));
  // none of these warns on the nominal values next to them
  CHECK_FALSE(Has(Of({"contact.half_backlash_um=50"}), "deflection_vs_backlash"));
}
