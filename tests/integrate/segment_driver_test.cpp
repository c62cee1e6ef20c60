// The segment driver: the schedule of stop times, crossing detection, and that any Stepper
// works behind it: an explicit-midpoint stepper written here (a new integrator is one
// class) reproduces the RK4 cross-check's located events on a gap crossing.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/segment_driver.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("segments stop at stage switches and at every input change", "[segment_driver]") {
  const Config c = testing::Nominal();
  const Plant plant = MakePlant(c);
  auto segs = BuildSegments(plant, c.sampling, {});
  REQUIRE(segs.size() == 3);
  CHECK(segs[0].k_end == 5000);
  CHECK(segs[1].k_end == 8000);
  CHECK(segs[2].stage == 2);
  std::vector<double> u(20001, 0.0);
  for (std::size_t k = 100; k < 200; ++k) u[k] = 0.5;
  segs = BuildSegments(plant, c.sampling, u);
  REQUIRE(segs.size() == 5);
  CHECK(segs[1].k_begin == 100);
  CHECK(segs[1].F_c_N == 500.0);
  CHECK(BuildSegments(plant, c.sampling, {}, true).size() == 20000);
}

TEST_CASE("a crossing counts only in the watched direction, landing on zero included", "[segment_driver]") {
  const std::vector<double> g0{-1, 1, 1, -1}, g1{0, -1, 2, 1};
  const std::vector<Direction> d{Direction::kRising, Direction::kFalling, Direction::kFalling, Direction::kInactive};
  const std::vector<char> c = Crossed(g0, g1, d);
  CHECK(c[0]);
  CHECK(c[1]);
  CHECK_FALSE(c[2]);
  CHECK_FALSE(c[3]);
}

namespace {
// explicit midpoint on a fixed grid: not accurate, only a stepper that is not CVODE or RK4
class Midpoint : public Stepper {
 public:
  explicit Midpoint(double h) : h_(h) {}
  const char* name() const override { return "midpoint"; }
  bool LocatesRoots() const override { return false; }
  void Restart(const OdeSystem* s, double t, std::span<const double> y, std::span<const Direction>) override {
    sys_ = s, t0_ = t1_ = t, y0_.assign(y.begin(), y.end()), y1_ = y0_;
  }
  void SetStopTime(double t) override { stop_ = t; }
  void Step(double t_stop, StepResult* r) override {
    t0_ = t1_, y0_ = y1_;
    const double t = std::min({t0_ + h_, t_stop, stop_});
    y1_ = Advance(t - t0_);
    t1_ = t;
    *r = StepResult{};
    r->t = t, r->y = y1_, r->at_stop = t >= std::min(t_stop, stop_);
  }
  void StateAt(double t, StateVector* y) override { *y = t == t1_ ? y1_ : Advance(t - t0_); }
  void AddStats(SolverStats* s) override { s->steps += 1; }

 private:
  StateVector Advance(double h) const {
    const std::size_t n = y0_.size();
    StateVector k1(n), k2(n), mid(n), out(n);
    sys_->Rhs(t0_, y0_, k1);
    for (std::size_t i = 0; i < n; ++i) mid[i] = y0_[i] + 0.5 * h * k1[i];
    sys_->Rhs(t0_ + 0.5 * h, mid, k2);
    for (std::size_t i = 0; i < n; ++i) out[i] = y0_[i] + h * k2[i];
    return out;
  }
  double h_;
  const OdeSystem* sys_ = nullptr;
  double t0_ = 0, t1_ = 0, stop_ = 0;
  StateVector y0_, y1_;
};
}  // namespace

TEST_CASE("any stepper drives a trial: a midpoint stepper matches RK4's events", "[segment_driver]") {
  // free flight out of contact: a reduced plant started with the gap closing fast
  Config c = testing::Reduced();
  c.task.horizon_s = 0.01;
  c.task.accel_end_s = 0.004;
  c.task.brake_end_s = 0.008;
  c.windows.mid_start_s = 0.0;
  c.windows.mid_end_s = 0.01;
  c.windows.steady_start_s = 0.005;
  c.learning.window_start_s = 0.0;
  c.learning.window_end_s = 0.01;
  c.learning.window_ramp_s = 0.001;
  const Plant plant = MakePlant(c);
  TrialInput in;
  in.x0 = StateVector{0.0, -0.2, 0.0, 0.0};  // inside the dead zone, moving toward -b_half
  Midpoint mp(1e-7);
  const TrialResult a = DriveTrial(plant, c.sampling, c.numerics, in, &mp, false);
  const TrialResult b = RunRk4(plant, c.sampling, c.numerics, in);
  REQUIRE(a.events.size() >= 2);
  REQUIRE(b.events.size() >= 2);
  CHECK(a.events[0].kind == b.events[0].kind);
  CHECK(a.events[0].t_s == Approx(b.events[0].t_s).margin(1e-9));
  // the closed form: x = v0 t + a t^2 / 2 with a = F_static / m_eq turns back and reaches
  // +b_half: the positive-root of a/2 t^2 + v0 t - b = 0
  const double a_acc = c.gear.static_load_N / plant.derived().equivalent_mass_kg, v0 = -0.2, bh = 150e-6;
  const double t_hit = (-v0 + std::sqrt(v0 * v0 + 2.0 * a_acc * bh)) / a_acc;
  CHECK(b.events[0].t_s == Approx(t_hit).epsilon(1e-8));
  CHECK(a.events[0].t_s == Approx(t_hit).epsilon(1e-6));
  CHECK(a.trace.size() == b.trace.size());
}
