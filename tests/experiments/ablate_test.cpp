// The Table 2 ablation: each case is the config change it names, the converged rows match
// docs/model.md, the undamped ones are flagged.

#include <catch2/catch.hpp>

#include "gearilc/experiments/ablate.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("ablation: converged rows match docs/model.md, undamped rows are flagged", "[experiment][ablation]") {
  const auto rows = RunAblation(testing::Nominal(), true);
  REQUIRE(rows.size() == 7);
  // docs/model.md: DTE um, F kN, loss %, re-engagements
  struct Ref { const char* key; double dte, f, loss; long re; };
  const Ref refs[] = {{"full", 19.66, 1.555, 3.10, 30},        {"no_backlash", 19.65, 1.586, 0, 0},
                      {"no_contact_nonlinearity", 19.65, 1.584, 0, 0}, {"no_tvms", 18.76, 1.174, 0, 0},
                      {"no_speed_resistance", 19.53, 1.403, 7.25, 44}};
  for (const auto& ref : refs) {
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.name == ref.key; });
    REQUIRE(it != rows.end());
    INFO(ref.key);
    CHECK(it->metrics.dte_ac_rms_um == Approx(ref.dte).epsilon(0.005));
    CHECK(it->metrics.mesh_force_ac_rms_kN == Approx(ref.f).epsilon(0.005));
    CHECK(std::fabs(it->metrics.contact_loss_pct - ref.loss) <= 0.1);
    CHECK(std::labs(it->metrics.reengagements - ref.re) <= 1);
    CHECK(it->check->all_converged);
  }
  // the vibro-impact rows: flagged unconverged, and in the page's regime
  const auto& nd = rows[4];
  const auto& cr = rows[6];
  REQUIRE(nd.name == "no_contact_damping");
  REQUIRE(cr.name == "combined_removal");
  CHECK_FALSE(nd.check->all_converged);
  CHECK_FALSE(cr.check->all_converged);
  CHECK(nd.metrics.dte_ac_rms_um > 21.0);
  CHECK(nd.metrics.dte_ac_rms_um < 25.0);
  CHECK(nd.metrics.contact_loss_pct > 9.0);
  CHECK(nd.metrics.contact_loss_pct < 20.0);
  CHECK(cr.metrics.dte_ac_rms_um > 40.0);
  CHECK(cr.metrics.contact_loss_pct > 20.0);
}
