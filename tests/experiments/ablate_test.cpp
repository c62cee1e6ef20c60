// The Table 2 ablation: each case is the config change it names, the converged rows match
// docs/model.md, the undamped ones are flagged.

#include <catch2/catch.hpp>

#include <algorithm>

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

TEST_CASE("a drivetrain's ablation runs each case on the whole train, then on each mesh alone", "[experiment][ablation]") {
  Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage.yaml"));
  c.task.horizon_s = 0.3, c.task.accel_end_s = 0.1, c.task.brake_end_s = 0.2;
  c.windows.mid_start_s = 0.05, c.windows.mid_end_s = 0.3, c.windows.steady_start_s = 0.2;
  c.learning.window_start_s = 0.05, c.learning.window_end_s = 0.3, c.learning.window_ramp_s = 0.01;
  // the paper's pair: the seven cases of Table 2 and nothing else
  CHECK(AblationPlan(testing::Nominal()).size() == 7);
  // two meshes, a torque load: a mesh's speed resistance has no load to act on, so its
  // no_speed_resistance and combined_removal (= no_contact_damping) cases are left out
  std::vector<std::string> keys;
  for (const auto& r : AblationPlan(c)) keys.push_back(r.key);
  CHECK(keys == std::vector<std::string>{"full", "no_backlash", "no_contact_nonlinearity", "no_tvms",
                                         "no_contact_damping", "no_speed_resistance", "combined_removal",
                                         "stage1.no_backlash", "stage1.no_contact_nonlinearity", "stage1.no_tvms",
                                         "stage1.no_contact_damping", "stage2.no_backlash",
                                         "stage2.no_contact_nonlinearity", "stage2.no_tvms",
                                         "stage2.no_contact_damping"});
  const auto rows = RunAblation(c, false);
  REQUIRE(rows.size() == keys.size());
  auto row = [&](const std::string& key) -> const TrialOutcome& {
    return rows[static_cast<std::size_t>(std::find(keys.begin(), keys.end(), key) - keys.begin())];
  };
  // stage2.no_tvms is the train with stage 2's harmonics removed from its config, bit for bit
  Config by_hand = c;
  by_hand.drivetrain.meshes[1].params.harmonics.clear();
  const TrialOutcome ref = RunTrial(by_hand, "ref", false);
  CHECK(row("stage2.no_tvms").result.trace.meshes[1].x_rel_m == ref.result.trace.meshes[1].x_rel_m);
  // stage 1 keeps its TVMS, stage 2's is constant in contact
  const auto& kt = row("stage2.no_tvms").result.trace.meshes;
  CHECK(*std::max_element(kt[0].k_t_N_per_m.begin(), kt[0].k_t_N_per_m.end()) >
        *std::min_element(kt[0].k_t_N_per_m.begin(), kt[0].k_t_N_per_m.end()));
  CHECK(*std::max_element(kt[1].k_t_N_per_m.begin(), kt[1].k_t_N_per_m.end()) ==
        *std::min_element(kt[1].k_t_N_per_m.begin(), kt[1].k_t_N_per_m.end()));
  // the whole train's no_contact_nonlinearity makes every mesh linear: no impacts on either
  for (const auto& e : row("no_contact_nonlinearity").result.events)
    CHECK((e.kind != EventKind::kReengagement && e.kind != EventKind::kFlankSwitch));
  // stage1.no_contact_nonlinearity leaves stage 2's backlash: stage 2 still loses contact
  long lost2 = 0;
  for (const auto& e : row("stage1.no_contact_nonlinearity").result.events)
    lost2 += e.mesh == 1 && e.kind == EventKind::kContactLoss;
  long lost2_full = 0;
  for (const auto& e : row("full").result.events) lost2_full += e.mesh == 1 && e.kind == EventKind::kContactLoss;
  CHECK((lost2 > 0) == (lost2_full > 0));
}

TEST_CASE("a mesh's ablation case is left out when its term is already off or has nothing to act on", "[ablation]") {
  Config c = LoadConfig(testing::SourcePath("configs/examples/two_stage.yaml"));
  c.terms.tvms = false;                                 // every mesh's TVMS off already
  c.drivetrain.meshes[1].params.half_backlash_m = 0.0;  // stage 2 has no dead zone
  std::vector<std::string> keys;
  for (const auto& r : AblationPlan(c)) keys.push_back(r.key);
  auto has = [&](const char* k) { return std::find(keys.begin(), keys.end(), k) != keys.end(); };
  CHECK(has("no_tvms"));  // the whole model's seven cases stay as Table 2 has them
  CHECK(!has("stage1.no_tvms"));
  CHECK(!has("stage2.no_tvms"));
  CHECK(has("stage1.no_backlash"));
  CHECK(!has("stage2.no_backlash"));
  CHECK(has("stage2.no_contact_nonlinearity"));  // the law still changes
  // the whole train's no_contact_nonlinearity makes every mesh linear, whatever the pair's law says
  Config linear = c;
  linear.gear.contact_law = "linear";
  AblationCases()[2].Apply(&linear);
  REQUIRE(AblationCases()[2].key == "no_contact_nonlinearity");
  for (const auto& m : linear.drivetrain.meshes) CHECK(m.params.contact_law == "linear");
}
