// Fixed-step classical RK4 as a stepper. Step ends lie on a fine grid of n_sub points per
// sample, computed from integers so it never drifts and its every n_sub-th point is a
// sample time exactly; a step after a restart inside a fine interval ends at that
// interval's end. Dense output at t is a fresh RK4 step of length t - t0 from the step start.

#include "gearilc/integrate/rk4_stepper.hpp"

#include <cmath>

namespace gearilc {

namespace {

class Rk4Stepper : public Stepper {
 public:
  Rk4Stepper(const Sampling& sampling, const Numerics& numerics)
      : fs_(sampling.rate_Hz), n_sub_(std::lround(sampling.period_s() / numerics.rk4_step_s)) {}

  const char* name() const override { return "rk4"; }
  bool LocatesRoots() const override { return false; }

  void Restart(const OdeSystem* system, double t, std::span<const double> y, std::span<const Direction>) override {
    system_ = system;
    t0_ = t1_ = t;
    y0_.assign(y.begin(), y.end());
    y1_ = y0_;
    const std::size_t n = y0_.size();
    for (auto* v : {&k1_, &k2_, &k3_, &k4_, &tmp_}) v->assign(n, 0.0);
    // the next fine point after t (a restart inside an interval keeps that interval's end)
    while (FineTime(next_) <= t) ++next_;
  }
  void SetStopTime(double t_stop) override { t_stop_ = t_stop; }

  void Step(double t_stop, StepResult* r) override {
    t0_ = t1_;
    y0_ = y1_;
    const double target = FineTime(next_);
    r->at_stop = target >= std::min(t_stop, t_stop_);
    r->t = r->at_stop ? std::min(t_stop, t_stop_) : target;
    Advance(y0_, r->t - t0_, &r->y);
    r->root = false;
    r->roots.clear();
    ++steps_;
    if (!r->at_stop || target <= r->t) ++next_;
    t1_ = r->t;
    y1_ = r->y;
  }

  void StateAt(double t, StateVector* y) override {
    if (t == t1_) {
      *y = y1_;
      return;
    }
    Advance(y0_, t - t0_, y);
  }

  void AddStats(SolverStats* s) override {
    s->steps += steps_;
    s->rhs_evals += rhs_;
    steps_ = rhs_ = 0;
  }

 private:
  // fine point j: sample j / n_sub plus its fraction, so point k n_sub is exactly k / fs
  double FineTime(long j) const {
    return (static_cast<double>(j / n_sub_) + static_cast<double>(j % n_sub_) / static_cast<double>(n_sub_)) / fs_;
  }

  void Advance(const StateVector& x, double h, StateVector* out) {
    const std::size_t n = x.size();
    system_->Rhs(t0_, x, k1_);
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = x[i] + 0.5 * h * k1_[i];
    system_->Rhs(t0_ + 0.5 * h, tmp_, k2_);
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = x[i] + 0.5 * h * k2_[i];
    system_->Rhs(t0_ + 0.5 * h, tmp_, k3_);
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = x[i] + h * k3_[i];
    system_->Rhs(t0_ + h, tmp_, k4_);
    out->resize(n);
    for (std::size_t i = 0; i < n; ++i) (*out)[i] = x[i] + h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
    rhs_ += 4;
  }

  double fs_;
  long n_sub_;
  const OdeSystem* system_ = nullptr;
  double t0_ = 0.0, t1_ = 0.0, t_stop_ = 0.0;
  StateVector y0_, y1_;
  StateVector k1_, k2_, k3_, k4_, tmp_;  // the stages, sized at the restart
  long next_ = 1;
  long steps_ = 0, rhs_ = 0;
};

}  // namespace

std::unique_ptr<Stepper> MakeRk4Stepper(const Sampling& sampling, const Numerics& numerics) {
  return std::make_unique<Rk4Stepper>(sampling, numerics);
}

}  // namespace gearilc
