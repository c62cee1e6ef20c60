#pragma once
// What an integrator is to the segment driver: a stepper that restarts, steps and gives
// dense output, on equations the driver hands it. The driver (segment_driver.hpp) owns
// the contact mode, event isolation, sample emission and budgets; a stepper knows nothing
// of gears. A new integrator is one class implementing Stepper.

#include <array>
#include <stdexcept>
#include <string>

#include "gearilc/integrate/trace.hpp"
#include "gearilc/model/plant.hpp"

namespace gearilc {

// y' = f(t, y) and the witness functions g(t, y) of the current segment; y is the
// integrated state (which may be a shifted coordinate, see input_response.hpp)
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual void Rhs(double t, const State& y, State* dydt) const = 0;
  virtual void Witnesses(double t, const State& y, PerSurface<double>* g) const = 0;
};

// what one step reached
struct StepResult {
  double t = 0.0;        // time reached (t_stop exactly when at_stop)
  State y{};             // the integrated state there
  bool at_stop = false;  // the step ended at the stop time
  bool root = false;     // a watched witness crossed at t (steppers that locate roots)
  Crossings roots;       // which ones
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
  virtual void Restart(const OdeSystem* system, double t, const State& y, const PerSurface<Direction>& dir) = 0;
  virtual void SetStopTime(double t_stop) = 0;
  // one step toward t_stop, never past it
  virtual StepResult Step(double t_stop) = 0;
  // the integrated state at t inside the last step (dense output)
  virtual State StateAt(double t) = 0;
  // add the stepper's counters (steps, right-hand sides, witnesses, restarts) to stats
  virtual void AddStats(SolverStats* stats) = 0;
};

}  // namespace gearilc
