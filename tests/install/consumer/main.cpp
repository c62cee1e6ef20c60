// one uncontrolled nominal trial through the installed library, and one learner update on
// its feedback: what a user's own program does first
#include <cmath>
#include <cstdio>

#include "gearilc/io/nominal.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/learner/supervisor.hpp"
#include "gearilc/version.hpp"

int main() {
  using namespace gearilc;
  const Config cfg = LoadNominalConfig();
  const Plant plant = MakePlant(cfg);
  const TrialResult r = SimulateTrial(plant, cfg.sampling, cfg.numerics);
  const TrialMetrics m = ComputeMetrics(r, cfg.windows, cfg.sampling);
  const std::size_t n = r.trace.x_rel_m.size();
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k) y[k] = (r.trace.x_rel_m[k] - plant.derived().x_bias_m) * 1e6;
  learner::Supervisor sup(
      learner::UpdateOperators(cfg.learning, n, cfg.sampling.rate_Hz, plant.derived().G_yu_kN_per_um));
  sup.Start(y, {m.contact_loss_pct, m.reengagements, m.mesh_force_peak_kN});
  const std::vector<double> u = sup.Propose();
  double peak = 0;
  for (double v : u) peak = std::max(peak, std::fabs(v));
  std::printf("gearilc %s: DTE AC RMS %.4f um, first input peak %.4f kN\n", kVersion, m.dte_ac_rms_um, peak);
  // the nominal baseline and a bounded, non-zero first input
  return std::fabs(m.dte_ac_rms_um - 19.6648) < 1e-3 && peak > 0 && peak <= cfg.learning.u_max_kN + 1e-12 ? 0 : 1;
}
