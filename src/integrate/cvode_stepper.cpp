// CVODE driver: one fixed mode per segment, roots on the switching surfaces, stop times at
// stage switches and input changes, ReInit after every located event, and the 10 kHz grid
// filled from CVODE's dense output (CVodeGetDky).

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <memory>
#include <string>

#include "gearilc/integrate/input_response.hpp"
#include "trial_recorder.hpp"

namespace gearilc {

namespace {

// what the C callbacks see: the plant and the segment's fixed mode, stage and input
struct CallbackData {
  const Plant* plant;
  Mode mode;
  int stage;
  HeldInput held;               // held input of the segment (direct coordinates)
  const InputResponse* split;   // non-null: CVODE integrates z = x - x_c
  std::string last_error;

  // the plant state from the integrated one
  State PlantState(double t, const State& y) const {
    if (!split) return y;
    double xc, vc;
    split->At(t, &xc, &vc);
    return {y[0] + xc, y[1] + vc, y[2], y[3]};
  }
  State Integrated(double t, const State& x) const {
    if (!split) return x;
    double xc, vc;
    split->At(t, &xc, &vc);
    return {x[0] - xc, x[1] - vc, x[2], x[3]};
  }
};

State ToState(N_Vector y) {
  const double* p = N_VGetArrayPointer(y);
  return {p[0], p[1], p[2], p[3]};
}

int RhsCallback(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  State dx;
  if (d->split) {
    // z'' = (F_load - F_mesh(x, v)) / m + (k x_c + c v_c) / m: the held force is in x_c
    double xc, vc;
    d->split->At(t, &xc, &vc);
    const State yz = ToState(y);
    d->plant->Rhs({yz[0] + xc, yz[1] + vc, yz[2], yz[3]}, d->mode, d->stage, HeldInput{}, &dx);
    dx[0] = yz[1];
    dx[1] += (d->split->k() * xc + d->split->c() * vc) / d->split->m();
  } else {
    d->plant->Rhs(ToState(y), d->mode, d->stage, d->held, &dx);
  }
  double* out = N_VGetArrayPointer(ydot);
  for (int i = 0; i < 4; ++i) out[i] = dx[i];
  return 0;
}

int RootCallback(realtype t, N_Vector y, realtype* gout, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  std::array<double, kNumSurfaces> g;
  d->plant->Witnesses(d->PlantState(t, ToState(y)), d->mode, &g);
  for (int i = 0; i < kNumSurfaces; ++i) gout[i] = g[i];
  return 0;
}

// keep CVODE's own message for the failure report instead of printing it
void ErrorCallback(int /*code*/, const char* /*module*/, const char* function, char* msg, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  d->last_error = std::string(function) + ": " + msg;
}

// owns every SUNDIALS object of one trial
struct CvodeSession {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, atol = nullptr, dky = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  ~CvodeSession() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (dky) N_VDestroy(dky);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

}  // namespace

TrialResult RunCvode(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                     const TrialInput& input) {
  detail::TrialRecorder rec(plant, sampling, numerics, input);
  // with the split coordinates the held input needs no stop times: only the stages do
  InputResponse split;
  const bool use_split = numerics.zoh_split && !input.u_kN.empty() && !input.controller;
  if (use_split) {
    std::vector<double> F(input.u_kN.size());
    for (std::size_t k = 0; k < F.size(); ++k) F[k] = 1000.0 * input.u_kN[k];
    const auto& g = plant.gear();
    split = InputResponse(F, sampling.rate_Hz, plant.derived().equivalent_mass_kg, g.mesh_stiffness_N_per_m,
                          g.contact_damping_N_s_per_m);
  }
  // an online controller decides at every sample, so every sample is a stop
  const auto segments = detail::BuildSegments(plant.task(), sampling,
                                              use_split ? std::vector<double>{} : input.u_kN,
                                              input.controller != nullptr);
  if (input.controller) input.controller->Reset();
  State x = input.x0 ? *input.x0 : plant.InitialState();
  CallbackData data{&plant, plant.ClassifyMode(x), 0, HeldInput{rec.InputForce(0), 0.0},
                    use_split ? &split : nullptr, {}};
  auto held_now = [&](double t) { return use_split ? HeldInput{split.ForceAt(t), 0.0} : data.held; };

  // set up CVODE once; every segment restarts it with ReInit
  CvodeSession s;
  auto check = [&](int flag, const char* call, double t) {
    if (flag < 0) {
      throw SolverFailure(std::string(call) + " failed (" + CVodeGetReturnFlagName(flag) + ")" +
                              (data.last_error.empty() ? "" : ": " + data.last_error),
                          t, x, data.mode);
    }
  };
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw SolverFailure("SUNContext_Create failed", 0, x, data.mode);
  s.y = N_VNew_Serial(4, s.ctx);
  s.atol = N_VNew_Serial(4, s.ctx);
  s.dky = N_VNew_Serial(4, s.ctx);
  double* yp = N_VGetArrayPointer(s.y);
  {
    const State y0 = data.Integrated(0.0, x);
    for (int i = 0; i < 4; ++i) yp[i] = y0[i];
  }
  double* ap = N_VGetArrayPointer(s.atol);
  ap[0] = numerics.atol_x_m;
  ap[1] = numerics.atol_v_m_per_s;
  ap[2] = numerics.atol_theta_rad;
  ap[3] = numerics.atol_omega_rad_per_s;
  const bool adams = numerics.method == CvodeMethod::kAdams;
  s.mem = CVodeCreate(adams ? CV_ADAMS : CV_BDF, s.ctx);
  check(CVodeSetErrHandlerFn(s.mem, ErrorCallback, &data), "CVodeSetErrHandlerFn", 0);
  check(CVodeInit(s.mem, RhsCallback, 0.0, s.y), "CVodeInit", 0);
  check(CVodeSetUserData(s.mem, &data), "CVodeSetUserData", 0);
  check(CVodeSVtolerances(s.mem, numerics.rtol, s.atol), "CVodeSVtolerances", 0);
  check(CVodeSetMaxStep(s.mem, numerics.max_step_s), "CVodeSetMaxStep", 0);
  check(CVodeSetMaxNumSteps(s.mem, numerics.max_steps), "CVodeSetMaxNumSteps", 0);
  check(CVodeRootInit(s.mem, kNumSurfaces, RootCallback), "CVodeRootInit", 0);
  check(CVodeSetNoInactiveRootWarn(s.mem), "CVodeSetNoInactiveRootWarn", 0);
  if (adams) {
    // non-stiff: functional (fixed-point) iteration, no Jacobian
    s.nls = SUNNonlinSol_FixedPoint(s.y, 0, s.ctx);
    check(CVodeSetNonlinearSolver(s.mem, s.nls), "CVodeSetNonlinearSolver", 0);
  } else {
    // BDF: Newton with a dense 4x4 difference-quotient Jacobian
    s.A = SUNDenseMatrix(4, 4, s.ctx);
    s.ls = SUNLinSol_Dense(s.y, s.A, s.ctx);
    check(CVodeSetLinearSolver(s.mem, s.ls, s.A), "CVodeSetLinearSolver", 0);
  }

  double t = 0.0;
  bool first = true;
  long steps_before = 0, rhs_before = 0, g_before = 0;
  // restart at (t, x) in the current mode: history is discarded, roots re-armed
  auto restart = [&](double t_stop) {
    if (!first) {
      const State y = data.Integrated(t, x);
      for (int i = 0; i < 4; ++i) yp[i] = y[i];
      check(CVodeReInit(s.mem, t, s.y), "CVodeReInit", t);
      ++rec.stats().reinits;
    }
    first = false;
    data.mode = rec.Settle(t, x, data.mode, data.stage, held_now(t));
    auto dir = plant.Directions(data.mode);
    check(CVodeSetRootDirection(s.mem, dir.data()), "CVodeSetRootDirection", t);
    check(CVodeSetStopTime(s.mem, t_stop), "CVodeSetStopTime", t);
  };
  // CVODE's counters restart at every ReInit: accumulate them
  auto harvest = [&]() {
    long n = 0;
    CVodeGetNumSteps(s.mem, &n);
    rec.stats().steps += n - steps_before;
    steps_before = n;
    CVodeGetNumRhsEvals(s.mem, &n);
    rec.stats().rhs_evals += n - rhs_before;
    rhs_before = n;
    CVodeGetNumGEvals(s.mem, &n);
    rec.stats().witness_evals += n - g_before;
    g_before = n;
  };
  // CVODE's mxstep counts per call and a call here is one step: the trial keeps its own budget
  long steps_in_segment = 0;
  bool dirty = false;  // the last segment ended with a change CVODE has not been restarted on
  auto reset_counters = [&]() { steps_before = rhs_before = g_before = 0; steps_in_segment = 0; };

  for (const auto& seg : segments) {
    const double t_end = rec.GridTime(seg.k_end);
    const int prev_stage = data.stage;
    const HeldInput prev_held = data.held;
    if (seg.stage != data.stage && seg.k_begin > 0) rec.LogStageSwitch(t, data.mode);
    data.stage = seg.stage;
    if (input.controller) {
      input.controller->Act(seg.k_begin, t, x, &data.held);
    } else {
      data.held = HeldInput{seg.F_c_N, 0.0};
    }
    // restart where the right-hand side jumps, or where the last segment ended with a change
    // CVODE has not seen (a mode change at its stop time, a bridged round-off gap); elsewhere
    // CVODE only gets the next stop time
    if (first || dirty || seg.stage != prev_stage || !(data.held == prev_held)) {
      if (!first) { harvest(); reset_counters(); }
      restart(t_end);
      dirty = false;
    } else {
      check(CVodeSetStopTime(s.mem, t_end), "CVodeSetStopTime", t);
    }
    // sample 0 in the settled mode; a controller's decision written into its sample
    if (seg.k_begin == 0) rec.Emit(0, x, data.mode);
    if (input.controller) rec.PatchHeld(seg.k_begin, data.held);

    while (true) {
      // a stop time within round-off of t: CVODE would refuse it (CV_TOO_CLOSE); bridge the
      // gap with one explicit Euler step and check the witnesses across it
      if (t_end - t < 1e-12 * std::max(1.0, std::fabs(t))) {
        std::array<double, kNumSurfaces> g0, g1;
        plant.Witnesses(x, data.mode, &g0);
        State dx;
        plant.Rhs(x, data.mode, data.stage, held_now(t), &dx);
        for (int i = 0; i < 4; ++i) x[i] += (t_end - t) * dx[i];
        ++rec.stats().rhs_evals;
        t = t_end;
        plant.Witnesses(x, data.mode, &g1);
        const auto crossed = detail::TrialRecorder::Crossed(g0, g1, plant.Directions(data.mode));
        if (detail::TrialRecorder::Any(crossed)) data.mode = rec.HandleCrossing(t, x, data.mode, crossed);
        while (rec.next_sample() <= seg.k_end) rec.Emit(rec.next_sample(), x, data.mode);
        dirty = true;  // x moved outside CVODE
        break;
      }
      double t_ret = t;
      const int flag = CVode(s.mem, t_end, s.y, &t_ret, CV_ONE_STEP);
      if (flag < 0) {
        x = data.PlantState(t, ToState(s.y));
        check(flag, "CVode", t);
      }
      // fill the grid up to the returned time from the dense output of this step
      const bool at_stop = flag == CV_TSTOP_RETURN || t_ret >= t_end;
      const long k_hi = at_stop ? seg.k_end - 1 : seg.k_end;
      while (rec.next_sample() <= k_hi && rec.GridTime(rec.next_sample()) <= t_ret) {
        const long k = rec.next_sample();
        check(CVodeGetDky(s.mem, rec.GridTime(k), 0, s.dky), "CVodeGetDky", t_ret);
        rec.Emit(k, data.PlantState(rec.GridTime(k), ToState(s.dky)), data.mode);
      }
      t = at_stop ? t_end : t_ret;
      x = data.PlantState(t, ToState(s.y));
      ++steps_in_segment;
      if (rec.stats().steps + steps_in_segment > numerics.max_steps)
        throw SolverFailure("step budget exceeded (" + std::to_string(numerics.max_steps) + " steps)", t, x,
                            data.mode);
      if (flag == CV_ROOT_RETURN) {
        // a located switch: new mode from the surfaces that fired, then restart there
        int found[kNumSurfaces];
        check(CVodeGetRootInfo(s.mem, found), "CVodeGetRootInfo", t);
        std::array<bool, kNumSurfaces> crossed{};
        for (int i = 0; i < kNumSurfaces; ++i) crossed[i] = found[i] != 0;
        data.mode = rec.HandleCrossing(t, x, data.mode, crossed);
        if (at_stop) {
          while (rec.next_sample() <= seg.k_end) rec.Emit(rec.next_sample(), x, data.mode);
          dirty = true;  // the new mode is not armed in CVODE yet
          break;
        }
        harvest();
        reset_counters();
        restart(t_end);
        continue;
      }
      if (at_stop) {
        rec.Emit(seg.k_end, x, data.mode);
        break;
      }
    }
  }
  harvest();
  return rec.Finish();
}

}  // namespace gearilc
