// The actuation-channel comparison of Sec. 3.5: no control, two speed-channel PIDs and
// CF-ILC on the same plant, task and windows.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/compare.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("compare: line-of-action learning beats the speed-channel PIDs on both metrics", "[pid][compare]") {
  const CompareResult r = RunCompare(testing::Nominal(), testing::Nominal().compare);
  REQUIRE(r.rows.size() == 4);
  const auto& pid = r.rows[1];
  const auto& ipid = r.rows[2];
  const auto& cf = r.rows[3];
  CHECK(r.rows[0].dte_suppression_pct == 0.0);
  CHECK(pid.peak_ratio <= 1.0);
  CHECK(ipid.peak_ratio <= 1.0);
  CHECK(cf.peak_ratio <= 1.0 + 1e-12);
  CHECK(cf.dte_suppression_pct > 5.0 * std::fabs(pid.dte_suppression_pct));
  CHECK(cf.force_suppression_pct > 5.0 * std::fabs(pid.force_suppression_pct));
  CHECK(cf.max_speed_deviation_rad_per_s < 1e-9);  // CF-ILC leaves the task alone
}

TEST_CASE("compare: the no-control row is the learning run's baseline, suppression is against it", "[compare]") {
  Config c = testing::Nominal();
  c.learning.trials = 2;
  const CompareResult r = RunCompare(c, c.compare);
  CHECK(r.rows[0].trial.metrics.dte_ac_rms_um == r.learning.baseline.metrics.dte_ac_rms_um);
  const auto& pid = r.rows[1];
  const double expect = 100.0 * (r.rows[0].trial.metrics.dte_ac_rms_um - pid.trial.metrics.dte_ac_rms_um) /
                        r.rows[0].trial.metrics.dte_ac_rms_um;
  CHECK(pid.dte_suppression_pct == Approx(expect).epsilon(1e-12));
  // every row carries its whole record (trace.h5 writes them): the no-control row the
  // baseline's, which the learning run holds once, in results[0]
  const TrialOutcome alone = RunTrial(c, "baseline", false);
  for (const auto& row : r.rows) {
    INFO(row.key);
    CHECK(row.trial.result.trace.size() == alone.result.trace.size());
  }
  CHECK(r.rows[0].trial.result.trace.x_rel_m == alone.result.trace.x_rel_m);
  CHECK(r.rows[0].trial.result.events.size() == alone.result.events.size());
  Config bad = c;
  bad.compare.accel_bound_rad_per_s2 = -1.0;
  CHECK_THROWS_AS(Validate(bad), ConfigError);  // the key's range
  CHECK_THROWS_AS(RunCompare(bad, bad.compare), ConfigError);  // and the experiment's own guard
  bad.compare.accel_bound_rad_per_s2 = 0.0;  // a zero bound: 0/0 in the peak ratio
  CHECK_THROWS_AS(RunCompare(bad, bad.compare), ConfigError);
}
