// CVODE as a stepper: CVodeInit on the first restart, CVodeReInit on every later one (its
// counters restart there, so they are added up at each restart), CV_ONE_STEP steps toward
// the stop time, root info from CVodeGetRootInfo and dense output from CVodeGetDky.

#include "gearilc/integrate/cvode_stepper.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace gearilc {

namespace {

void ToState(N_Vector y, std::size_t n, StateVector* out) {
  const double* p = N_VGetArrayPointer(y);
  out->assign(p, p + n);
}

class CvodeStepper : public Stepper {
 public:
  explicit CvodeStepper(const Numerics& numerics) : numerics_(numerics) {}
  ~CvodeStepper() override {
    if (mem_) CVodeFree(&mem_);
    if (nls_) SUNNonlinSolFree(nls_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (dky_) N_VDestroy(dky_);
    if (atol_) N_VDestroy(atol_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  CvodeStepper(const CvodeStepper&) = delete;
  CvodeStepper& operator=(const CvodeStepper&) = delete;

  const char* name() const override { return "cvode"; }
  bool LocatesRoots() const override { return true; }

  void Restart(const OdeSystem* system, double t, std::span<const double> y, std::span<const Direction> dir) override {
    system_ = system;
    if (mem_ && (system->size() != n_ || system->witness_count() != n_g_)) throw StepperError("the system changed size");
    n_ = system->size();
    n_g_ = system->witness_count();
    double* yp = N_VGetArrayPointer(Vector());
    for (std::size_t i = 0; i < n_; ++i) yp[i] = y[i];
    if (!mem_) {
      Create(t);
    } else {
      Harvest();
      Check(CVodeReInit(mem_, t, y_), "CVodeReInit");
    }
    for (std::size_t i = 0; i < n_g_; ++i) dir_[i] = static_cast<int>(dir[i]);
    Check(CVodeSetRootDirection(mem_, dir_.data()), "CVodeSetRootDirection");
  }

  void SetStopTime(double t_stop) override { Check(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime"); }

  void Step(double t_stop, StepResult* r) override {
    const int flag = CVode(mem_, t_stop, y_, &r->t, CV_ONE_STEP);
    Check(flag, "CVode");
    ToState(y_, n_, &r->y);
    r->at_stop = flag == CV_TSTOP_RETURN || r->t >= t_stop;
    r->root = flag == CV_ROOT_RETURN;
    if (r->root) {
      Check(CVodeGetRootInfo(mem_, found_.data()), "CVodeGetRootInfo");
      r->roots.resize(n_g_);
      for (std::size_t i = 0; i < n_g_; ++i) r->roots[i] = found_[i] != 0;
    } else {
      r->roots.clear();
    }
  }

  void StateAt(double t, StateVector* y) override {
    Check(CVodeGetDky(mem_, t, 0, dky_), "CVodeGetDky");
    ToState(dky_, n_, y);
  }

  void AddStats(SolverStats* s) override {
    Harvest();
    s->steps += steps_;
    s->rhs_evals += rhs_;
    s->witness_evals += g_;
    s->error_test_fails += etf_;
    s->nonlinear_fails += ncf_;
    steps_ = rhs_ = g_ = etf_ = ncf_ = 0;
  }

 private:
  static int RhsCallback(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeStepper*>(user);
    self->system_->Rhs(t, {N_VGetArrayPointer(y), self->n_}, {N_VGetArrayPointer(ydot), self->n_});
    return 0;
  }
  static int RootCallback(realtype t, N_Vector y, realtype* gout, void* user) {
    auto* self = static_cast<CvodeStepper*>(user);
    self->system_->Witnesses(t, {N_VGetArrayPointer(y), self->n_}, {gout, self->n_g_});
    return 0;
  }
  // keep CVODE's own message for the failure report instead of printing it
  static void ErrorCallback(int, const char*, const char* function, char* msg, void* user) {
    static_cast<CvodeStepper*>(user)->last_error_ = std::string(function) + ": " + msg;
  }

  N_Vector Vector() {
    if (!ctx_ && SUNContext_Create(nullptr, &ctx_) != 0) throw StepperError("SUNContext_Create failed");
    if (!y_) y_ = N_VNew_Serial(static_cast<sunindextype>(n_), ctx_);
    return y_;
  }

  void Create(double t) {
    const auto n = static_cast<sunindextype>(n_);
    atol_ = N_VNew_Serial(n, ctx_);
    dky_ = N_VNew_Serial(n, ctx_);
    double* ap = N_VGetArrayPointer(atol_);
    const auto atol = AbsoluteTolerances(system_->Kinds(), numerics_);
    for (std::size_t i = 0; i < n_; ++i) ap[i] = atol[i];
    dir_.assign(n_g_, 0);
    found_.assign(n_g_, 0);
    const bool adams = numerics_.method != CvodeMethod::kBdf;
    mem_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx_);
    if (!mem_) throw StepperError("CVodeCreate failed");
    Check(CVodeSetErrHandlerFn(mem_, ErrorCallback, this), "CVodeSetErrHandlerFn");
    Check(CVodeInit(mem_, RhsCallback, t, y_), "CVodeInit");
    Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    Check(CVodeSVtolerances(mem_, numerics_.rtol, atol_), "CVodeSVtolerances");
    Check(CVodeSetMaxStep(mem_, numerics_.max_step_s), "CVodeSetMaxStep");
    Check(CVodeSetMaxNumSteps(mem_, numerics_.max_steps), "CVodeSetMaxNumSteps");
    Check(CVodeRootInit(mem_, static_cast<int>(n_g_), RootCallback), "CVodeRootInit");
    Check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
    if (numerics_.method == CvodeMethod::kAdams) {
      // non-stiff: functional (fixed-point) iteration, no Jacobian
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      Check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    } else {
      // BDF, or Adams past its fixed-point bound: Newton with a dense difference-quotient Jacobian
      A_ = SUNDenseMatrix(n, n, ctx_);
      ls_ = SUNLinSol_Dense(y_, A_, ctx_);
      Check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
      if (numerics_.method == CvodeMethod::kAdamsNewton) {
        // the Jacobian only speeds the iteration up: kept for 500 steps and the iteration
        // matrix for 100 (CVODE: 51 and 20), it costs the planetary trial 0.78x the time
        // instead of 1.11x (docs/planetary.md); a failed iteration renews both
        Check(CVodeSetJacEvalFrequency(mem_, 500), "CVodeSetJacEvalFrequency");
        Check(CVodeSetLSetupFrequency(mem_, 100), "CVodeSetLSetupFrequency");
      }
    }
  }

  // CVODE's counters restart at every ReInit: add them up before it
  void Harvest() {
    if (!mem_) return;
    long n = 0;
    CVodeGetNumSteps(mem_, &n);
    steps_ += n;
    CVodeGetNumRhsEvals(mem_, &n);
    rhs_ += n;
    CVodeGetNumGEvals(mem_, &n);
    g_ += n;
    CVodeGetNumErrTestFails(mem_, &n);
    etf_ += n;
    CVodeGetNumNonlinSolvConvFails(mem_, &n);
    ncf_ += n;
  }

  void Check(int flag, const char* call) const {
    if (flag >= 0) return;
    // CVodeGetReturnFlagName returns a malloc'ed string: ours to free
    char* name = CVodeGetReturnFlagName(flag);
    const std::string flag_name = name ? name : "unknown flag";
    std::free(name);
    throw StepperError(std::string(call) + " failed (" + flag_name + ")" + (last_error_.empty() ? "" : ": " + last_error_));
  }

  const Numerics numerics_;
  const OdeSystem* system_ = nullptr;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, atol_ = nullptr, dky_ = nullptr;
  void* mem_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  std::size_t n_ = 0, n_g_ = 0;       // states, witnesses
  std::vector<int> dir_, found_;       // root directions and root info, one per witness
  long steps_ = 0, rhs_ = 0, g_ = 0, etf_ = 0, ncf_ = 0;
  std::string last_error_;
};

}  // namespace

std::unique_ptr<Stepper> MakeCvodeStepper(const Numerics& numerics) {
  return std::make_unique<CvodeStepper>(numerics);
}

}  // namespace gearilc
