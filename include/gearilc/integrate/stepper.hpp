#pragma once
// What an integrator is to the segment driver: a stepper that restarts, steps and gives
// dense output, on equations the driver hands it, of a size known at run time. The driver
// (segment_driver.hpp) owns the contact modes, event isolation, sample emission and
// budgets; a stepper knows nothing of gears. A new integrator is one class implementing
// Stepper and one entry of Steppers().

#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "gearilc/integrate/trace.hpp"
#include "gearilc/model/hybrid_system.hpp"

namespace gearilc {

// y' = f(t, y) and the witness functions g(t, y) of the current segment; y is the
// integrated state (which may be a shifted coordinate, see input_response.hpp)
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual std::size_t size() const = 0;
  virtual std::size_t witness_count() const = 0;
  // the unit of each (position, velocity) pair: the absolute tolerances
  virtual std::vector<CoordinateKind> Kinds() const = 0;
  virtual void Rhs(double t, std::span<const double> y, std::span<double> dydt) const = 0;
  virtual void Witnesses(double t, std::span<const double> y, std::span<double> g) const = 0;
};

// what one step reached
struct StepResult {
  double t = 0.0;          // time reached (t_stop exactly when at_stop)
  StateVector y;           // the integrated state there
  bool at_stop = false;    // the step ended at the stop time
  bool root = false;       // a watched witness crossed at t (steppers that locate roots)
  std::vector<char> roots;  // which ones, one per witness
};

// a stepper failed (the driver adds the time and state)
class StepperError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual const char* name() const = 0;
  // true: Step() reports witness roots itself; false: the driver isolates them by bisection
  virtual bool LocatesRoots() const = 0;
  // (re)start at (t, y) on system: history discarded, the witnesses armed in directions dir
  virtual void Restart(const OdeSystem* system, double t, std::span<const double> y, std::span<const Direction> dir) = 0;
  virtual void SetStopTime(double t_stop) = 0;
  // one step toward t_stop, never past it, into r (its vectors' storage reused: the driver
  // steps without allocating)
  virtual void Step(double t_stop, StepResult* r) = 0;
  StepResult Step(double t_stop) {
    StepResult r;
    Step(t_stop, &r);
    return r;
  }
  // the integrated state at t inside the last step (dense output), into y
  virtual void StateAt(double t, StateVector* y) = 0;
  StateVector StateAt(double t) {
    StateVector y;
    StateAt(t, &y);
    return y;
  }
  // add the stepper's counters (steps, right-hand sides, witnesses, restarts) to stats
  virtual void AddStats(SolverStats* stats) = 0;
};

// the absolute tolerance of each state from its pair's kind
std::vector<double> AbsoluteTolerances(const std::vector<CoordinateKind>& kinds, const Numerics& numerics);

}  // namespace gearilc
