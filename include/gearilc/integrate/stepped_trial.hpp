#pragma once
// A trial advanced by its caller, sample by sample, with the input it sets before each
// advance: what a co-simulation master (an FMU's doStep) or a hardware-in-the-loop bench
// drives. The same segment driver as SimulateTrial integrates it, with the same event
// location, settle step and budgets; the input is held on the sampling grid as an online
// controller's is (split coordinates for one actuator on a stepper that takes them). While the
// input stays from one advance to the next the stepper does not stop between them: a trial
// driven with an unchanged input steps as SimulateTrial's does.

#include <memory>
#include <span>
#include <vector>

#include "gearilc/integrate/integrator.hpp"
#include "gearilc/integrate/trace.hpp"
#include "gearilc/model/hybrid_system.hpp"
#include "gearilc/model/params.hpp"

namespace gearilc {

class SteppedTrial {
 public:
  // the plant, grid and numerics must outlive the trial; the stepper is numerics.integrator
  SteppedTrial(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics);
  ~SteppedTrial();
  SteppedTrial(const SteppedTrial&) = delete;
  SteppedTrial& operator=(const SteppedTrial&) = delete;

  // the actuators' inputs (kilo-units, as TrialInput::u_kN), held from the next sample on
  std::size_t input_count() const;
  void SetInput(std::span<const double> u_kN);
  // integrate through grid sample k (> sample(), <= last_sample()); throws SolverFailure
  void AdvanceTo(long k);
  long sample() const { return k_; }  // the last sample reached (0 before any advance)
  long last_sample() const { return n_last_; }
  double rate_Hz() const { return fs_; }
  // the record so far: every sample 0 .. sample() (before any advance: sample 0 alone), the
  // events located, the state at sample()
  const Trace& trace() const;
  const std::vector<Event>& events() const;
  // advances whose input stayed run ahead: the step past their end sample is kept for the
  // next advance, and stands if its input stays too. Steps that did not (their trial went back
  // to the end sample and restarted there) so far:
  long rollbacks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long k_ = 0, n_last_ = 0;
  double fs_ = 0.0;
};

}  // namespace gearilc
