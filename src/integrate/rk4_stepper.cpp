// Fixed-step classical RK4 with event location by bisection: the independent cross-check
// of the CVODE driver. The step divides the sampling period, so grid samples fall on step
// ends; a step in which a watched witness crosses is bisected on its length (each trial
// length is a fresh RK4 step from the step start) down to event_time_tol_s, the mode is
// changed just past the crossing, and the rest of the step is taken in the new mode.

#include <cmath>

#include "trial_recorder.hpp"

namespace gearilc {

namespace {

State Rk4Step(const Plant& plant, const State& x, const Mode& mode, int stage, const HeldInput& F_c, double h,
              long* n_rhs) {
  State k1, k2, k3, k4, tmp;
  plant.Rhs(x, mode, stage, F_c, &k1);
  for (int i = 0; i < 4; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
  plant.Rhs(tmp, mode, stage, F_c, &k2);
  for (int i = 0; i < 4; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
  plant.Rhs(tmp, mode, stage, F_c, &k3);
  for (int i = 0; i < 4; ++i) tmp[i] = x[i] + h * k3[i];
  plant.Rhs(tmp, mode, stage, F_c, &k4);
  State out;
  for (int i = 0; i < 4; ++i) out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  *n_rhs += 4;
  return out;
}

}  // namespace

TrialResult RunRk4(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                   const TrialInput& input) {
  detail::TrialRecorder rec(plant, sampling, numerics, input);
  const auto segments = detail::BuildSegments(plant.task(), sampling, input.u_kN);
  State x = input.x0 ? *input.x0 : plant.InitialState();
  Mode mode = plant.ClassifyMode(x);
  auto& st = rec.stats();
  const long n_sub = std::lround(sampling.period_s() / numerics.rk4_step_s);
  const double fine_rate = sampling.rate_Hz * static_cast<double>(n_sub);
  int stage = 0;
  double t = 0.0;
  HeldInput held;
  if (input.controller) input.controller->Reset();

  for (const auto& seg : segments) {
    if (seg.stage != stage && seg.k_begin > 0) rec.LogStageSwitch(t, mode);
    stage = seg.stage;
    for (long k = seg.k_begin; k < seg.k_end; ++k) {
      // the held input of the sample: the segment's, or an online controller's decision
      if (input.controller) input.controller->Act(k, t, x, &held);
      else held = HeldInput{seg.F_c_N, 0.0};
      // the mode agrees with the state at a segment start, sample 0 is emitted settled
      if (k == seg.k_begin) mode = rec.Settle(t, x, mode, stage, held);
      if (k == 0) rec.Emit(0, x, mode);
      if (input.controller) rec.PatchHeld(k, held);
      for (long j = 0; j < n_sub; ++j) {
        // step end on the fine grid, computed from integers so the grid never drifts
        const double t_next = static_cast<double>(k * n_sub + j + 1) / fine_rate;
        while (t < t_next) {
          const double h = t_next - t;
          std::array<double, kNumSurfaces> g0, g1;
          plant.Witnesses(x, mode, &g0);
          const auto dir = plant.Directions(mode);
          State x1 = Rk4Step(plant, x, mode, stage, held, h, &st.rhs_evals);
          plant.Witnesses(x1, mode, &g1);
          st.witness_evals += 2;
          auto crossed = detail::TrialRecorder::Crossed(g0, g1, dir);
          if (!detail::TrialRecorder::Any(crossed)) {
            x = x1;
            t = t_next;
            if (++st.steps > numerics.max_steps)
              throw SolverFailure("step budget exceeded (" + std::to_string(numerics.max_steps) + " steps)", t,
                                  x, mode);
            break;
          }
          // bisect the step length for the earliest crossing of any watched surface
          double lo = 0.0, hi = h;
          State x_hi = x1;
          while (hi - lo > numerics.event_time_tol_s) {
            const double mid = 0.5 * (lo + hi);
            const State xm = Rk4Step(plant, x, mode, stage, held, mid, &st.rhs_evals);
            plant.Witnesses(xm, mode, &g1);
            ++st.witness_evals;
            const auto c = detail::TrialRecorder::Crossed(g0, g1, dir);
            if (detail::TrialRecorder::Any(c)) {
              hi = mid;
              x_hi = xm;
              crossed = c;
            } else {
              lo = mid;
            }
          }
          // switch just past the crossing and take the rest of the step in the new mode
          x = x_hi;
          t = (hi >= h) ? t_next : t + hi;
          ++st.steps;
          mode = rec.HandleCrossing(t, x, mode, crossed);
          // a crossing that lands exactly on a surface of the new mode is settled at once
          mode = rec.Settle(t, x, mode, stage, held);
        }
      }
      rec.Emit(k + 1, x, mode);
    }
    t = rec.GridTime(seg.k_end);
  }
  return rec.Finish();
}

}  // namespace gearilc
