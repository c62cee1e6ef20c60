// Case draws, the case record, and the section 3.6 statistics on hand-built records.

#include <catch2/catch.hpp>

#include "gearilc/experiments/perturb.hpp"
#include "gearilc/experiments/random.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("case draws depend only on (seed, case) and respect the floor", "[perturb]") {
  PerturbOptions o;
  const auto a = DrawCase(o, 2026, 17), b = DrawCase(o, 2026, 17), c = DrawCase(o, 2026, 18);
  CHECK(a.factor == b.factor);
  CHECK(a.noise_um == b.noise_um);
  CHECK(a.factor != c.factor);
  o.sigma_damping = 50.0;  // wild spread: the floor must hold
  for (long i = 0; i < 200; ++i) {
    const auto d = DrawCase(o, 1, i);
    for (double f : d.factor) REQUIRE(f >= 0.05);
    REQUIRE(d.noise_um >= 0.0);
  }
}

TEST_CASE("every factor group scales exactly its members, and the floor binds", "[perturb]") {
  const Config base = testing::Nominal();
  // one group at a time at 1.5: its members scale by 1.5, everything else is untouched
  struct Member {
    FactorGroup group;
    double (*get)(const LearningProblem&);
    double epsilon = 1e-15;
  };
  const Member members[] = {
      {FactorGroup::kStiffness, [](const LearningProblem& c) { return c.gear.mesh_stiffness_N_per_m; }},
      {FactorGroup::kStiffness, [](const LearningProblem& c) { return c.gear.harmonics[0].amplitude_N_per_m; }},
      {FactorGroup::kSpeed, [](const LearningProblem& c) { return c.task.high_speed_rad_per_s; }},
      {FactorGroup::kSpeed, [](const LearningProblem& c) { return c.task.low_speed_rad_per_s; }},
      {FactorGroup::kResistance, [](const LearningProblem& c) { return c.gear.speed_linear_N_s_per_rad; }},
      {FactorGroup::kResistance, [](const LearningProblem& c) { return c.gear.speed_quadratic_N_s2_per_rad2; }},
      {FactorGroup::kBacklash, [](const LearningProblem& c) { return c.gear.half_backlash_m; }},
      {FactorGroup::kDamping, [](const LearningProblem& c) { return c.gear.contact_damping_N_s_per_m; }},
      {FactorGroup::kLoad, [](const LearningProblem& c) { return c.gear.static_load_N; }},
      {FactorGroup::kTe, [](const LearningProblem& c) { return c.gear.te_amplitude_m; }},
      {FactorGroup::kInertiaPinion, [](const LearningProblem& c) { return c.gear.inertia_pinion_kg_m2; }},
      {FactorGroup::kInertiaGear, [](const LearningProblem& c) { return c.gear.inertia_gear_kg_m2; }},
      // the control groups scale the learner's settings (1 - q_f loses digits: 1e-12)
      {FactorGroup::kGain, [](const LearningProblem& c) { return c.learning.gamma0; }},
      {FactorGroup::kGain, [](const LearningProblem& c) { return c.learning.gamma_max; }},
      {FactorGroup::kRetention, [](const LearningProblem& c) { return 1.0 - c.learning.q_f; }, 1e-12},
      {FactorGroup::kCutoff, [](const LearningProblem& c) { return c.learning.cutoff_Hz; }},
      {FactorGroup::kBounds, [](const LearningProblem& c) { return c.learning.u_min_kN; }},
      {FactorGroup::kBounds, [](const LearningProblem& c) { return c.learning.u_max_kN; }},
      {FactorGroup::kBounds, [](const LearningProblem& c) { return c.learning.du_max_kN; }},
  };
  for (int g = 0; g < kNumFactorGroups; ++g) {
    CaseDraw d;
    d.factor.fill(1.0);
    d.factor[static_cast<std::size_t>(g)] = 1.5;
    const LearningProblem c = ApplyDraw(base, d, 1, 0);
    for (const auto& m : members) {
      INFO("group " << FactorGroupName(static_cast<FactorGroup>(g)) << ", member of " << FactorGroupName(m.group));
      CHECK(m.get(c) == Approx(m.get(base) * (static_cast<int>(m.group) == g ? 1.5 : 1.0)).epsilon(m.epsilon));
    }
    CHECK(c.task.accel_end_s == base.task.accel_end_s);
    CHECK(c.gear.separated_damping_N_s_per_m == base.gear.separated_damping_N_s_per_m);
  }
  // f = max(1 + sigma xi, floor): with sigma 100 about half the draws are below the floor
  PerturbOptions o;
  o.sigma_load = 100.0;
  int floored = 0;
  for (long i = 0; i < 400; ++i) floored += DrawCase(o, 3, i).factor[static_cast<int>(FactorGroup::kLoad)] == 0.05;
  CHECK(floored > 150);
  CHECK(floored < 250);
}

TEST_CASE("a draw scales its groups together", "[perturb]") {
  const Config base = testing::Nominal();
  CaseDraw d;
  d.factor.fill(1.0);
  d.factor[static_cast<int>(FactorGroup::kStiffness)] = 1.1;
  d.factor[static_cast<int>(FactorGroup::kSpeed)] = 0.9;
  d.factor[static_cast<int>(FactorGroup::kResistance)] = 1.3;
  d.noise_um = 0.2;
  const LearningProblem c = ApplyDraw(base, d, 1, 0);
  CHECK(c.gear.mesh_stiffness_N_per_m == Approx(1.1 * base.gear.mesh_stiffness_N_per_m));
  CHECK(c.gear.harmonics[1].amplitude_N_per_m / c.gear.mesh_stiffness_N_per_m ==
        Approx(base.gear.harmonics[1].amplitude_N_per_m / base.gear.mesh_stiffness_N_per_m));
  CHECK(c.task.high_speed_rad_per_s / c.task.low_speed_rad_per_s ==
        Approx(base.task.high_speed_rad_per_s / base.task.low_speed_rad_per_s));
  CHECK(c.task.high_speed_rad_per_s == Approx(0.9 * base.task.high_speed_rad_per_s));
  CHECK(c.gear.speed_quadratic_N_s2_per_rad2 == Approx(1.3 * base.gear.speed_quadratic_N_s2_per_rad2));
  CHECK(c.gear.half_backlash_m == base.gear.half_backlash_m);
  CHECK(c.noise.amplitude_um == 0.2);
}

TEST_CASE("percentiles interpolate linearly (numpy's default)", "[perturb]") {
  const std::vector<double> v{7, 1, 3, 5};  // sorted 1 3 5 7
  CHECK(Percentile(v, 50) == Approx(4.0));
  CHECK(Percentile(v, 25) == Approx(2.5));
  CHECK(Percentile(v, 75) == Approx(5.5));
  CHECK(Percentile({2.0}, 25) == 2.0);
}

TEST_CASE("batch statistics on hand-built records", "[perturb]") {
  std::vector<CaseRecord> cs(5);
  const double dte[] = {10, 12, -1, 0, 20}, force[] = {20, 30, 5, 10, 40};
  const int sel[] = {5, 5, 7, 0, 3};
  for (int i = 0; i < 5; ++i) {
    cs[i].index = i;
    cs[i].dte_suppression_pct = dte[i];
    cs[i].force_suppression_pct = force[i];
    cs[i].selected_trial = sel[i];
    cs[i].unsafe_executed = i;
    cs[i].nr_unsafe_executed = 2 * i;
    cs[i].nr_unsafe_retained = 2 * i;
  }
  CaseRecord failed;
  failed.index = 5;
  failed.failed = true;
  cs.push_back(failed);
  const auto s = ComputeBatchStatistics(cs, 10);
  CHECK(s.cases == 6);
  CHECK(s.completed == 5);
  CHECK(s.failed == 1);
  CHECK(s.failed_cases == std::vector<long>{5});
  CHECK(s.dte_suppression_pct.mean == Approx(41.0 / 5));
  CHECK(s.dte_suppression_pct.median == Approx(10.0));
  CHECK(s.both_positive == 3);     // cases 0, 1, 4
  CHECK(s.dte_nonnegative == 4);   // 0 counts
  CHECK(s.force_nonnegative == 5);
  CHECK(s.fallback_to_baseline == 1);
  CHECK(s.selected_trial_histogram[5] == 2);
  CHECK(s.unsafe_executed == 10);
  CHECK(s.norollback_unsafe_executed == 20);
}

TEST_CASE("the noise is drawn after the physical groups, the control groups after it, each floored", "[perturb]") {
  PerturbOptions o;
  const auto d = DrawCase(o, 2026, 17);
  Random rng(2026, 17);
  for (int g = 0; g < kNumPhysicalGroups; ++g) rng.Normal();
  CHECK(d.noise_um == o.noise_scale_um * rng.HalfNormal());
  CHECK(d.factor[static_cast<int>(FactorGroup::kGain)] == std::max(1.0 + o.sigma_gain * rng.Normal(), o.factor_floor));
}

TEST_CASE("the control groups are floored too", "[perturb]") {
  PerturbOptions o;
  o.sigma_gain = o.sigma_retention = o.sigma_cutoff = o.sigma_bounds = 50.0;
  for (long i = 0; i < 200; ++i)
    for (double f : DrawCase(o, 1, i).factor) REQUIRE(f >= o.factor_floor);
}

TEST_CASE("perturb.spread_scale widens every physical spread and no control one", "[perturb]") {
  PerturbOptions one, two;
  two.spread_scale = 2.0;
  for (long i = 0; i < 50; ++i) {
    const auto a = DrawCase(one, 2026, i), b = DrawCase(two, 2026, i);
    for (int g = 0; g < kNumFactorGroups; ++g) {
      const double fa = a.factor[static_cast<std::size_t>(g)], fb = b.factor[static_cast<std::size_t>(g)];
      INFO("case " << i << ", group " << FactorGroupName(static_cast<FactorGroup>(g)));
      if (g >= kNumPhysicalGroups) {
        CHECK(fb == fa);  // the control spreads are not scaled
      } else if (fa > one.factor_floor && fb > two.factor_floor) {
        CHECK(fb - 1.0 == Approx(2.0 * (fa - 1.0)).epsilon(1e-12));  // the same normal, twice the spread
      }
    }
    CHECK(b.noise_um == a.noise_um);
  }
  // 1 is the identity, bit for bit (the stored batches do not move)
  PerturbOptions same;
  same.spread_scale = 1.0;
  CHECK(DrawCase(same, 7, 3).factor == DrawCase(PerturbOptions{}, 7, 3).factor);
}

TEST_CASE("a case refuses perturbation options that would make a factor zero or negative", "[perturb]") {
  const Config base = testing::Nominal();
  PerturbOptions o = base.perturb;
  REQUIRE_FALSE(o.Check().has_value());
  o.factor_floor = 0.0;  // a factor of 0: a massless pinion, a zero stiffness
  CHECK_THROWS_AS(RunCase(base, o, 1, 0), ConfigError);
  o = base.perturb;
  o.sigma_damping = -0.1;
  REQUIRE(o.Check().has_value());
  CHECK(o.Check()->key == "perturb.sigma_damping");
  CHECK_THROWS_AS(RunCase(base, o, 1, 0), ConfigError);
}
