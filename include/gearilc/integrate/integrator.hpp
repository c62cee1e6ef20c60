#pragma once
// Integrating one trial of the hybrid plant. Two independent integrators sit behind one
// call: SUNDIALS CVODE with root-finding on every switching surface (the default), and a
// fixed-step RK4 with event location by bisection (the cross-check). Both integrate one
// fixed mode per segment, stop at every stage switch, locate each switch, change mode and
// restart. A held input is applied exactly: RK4 steps on the sample grid; CVODE either
// integrates split coordinates (numerics.zoh_split, input_response.hpp) or stops and
// restarts at every sample where the input changes.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <memory>

#include "gearilc/integrate/stepper.hpp"
#include "gearilc/integrate/trace.hpp"
#include "gearilc/model/hybrid_system.hpp"
#include "gearilc/model/params.hpp"

namespace gearilc {

// a controller sampled on the grid: at each sample k it sees the controlled mesh's state
// and sets what is held on [t_k, t_{k+1}) (a line-of-action force and/or a speed-channel
// acceleration)
class OnlineController {
 public:
  virtual ~OnlineController() = default;
  virtual void Reset() = 0;
  virtual void Act(long k, double t_s, const MeshState& x, HeldInput* held) = 0;
};

// what a trial is driven by
struct TrialInput {
  std::vector<double> u_kN;       // zero-order-held input on the grid (empty: none); Eq. 18
  // the further actuators' inputs (HybridSystem::input_count() - 1 of them, or none), each
  // zero-order held on the grid in kilo-units as u_kN is (kN on a line of action, kN m on a
  // body): 1000 x each is held. With any, the driver integrates direct coordinates
  std::vector<std::vector<double>> more_inputs;
  std::optional<StateVector> x0;  // initial state override (default: Eq. 16)
  OnlineController* controller = nullptr;  // decides the held input sample by sample (u_kN unused)
};

// a trial the integrator could not finish: where, in what state, and why
class SolverFailure : public std::runtime_error {
 public:
  // state_text: the model's one-line description of the state and modes (HybridSystem::Describe)
  SolverFailure(const std::string& what, double t_s, StateVector x, Modes modes, std::string state_text);
  double t_s() const { return t_s_; }
  const StateVector& state() const { return x_; }
  const Modes& modes() const { return modes_; }
  const std::string& reason() const { return reason_; }  // what failed, without the time and state
  // the same failure, said to have happened in context (e.g. the --check repeat)
  SolverFailure In(const std::string& context) const {
    return SolverFailure(context + ": " + reason_, t_s_, x_, modes_, state_text_);
  }

 private:
  std::string reason_;
  double t_s_;
  StateVector x_;
  Modes modes_;
  std::string state_text_;
};

// the registry of steppers: a name, a factory, and whether CVODE-style split coordinates
// absorb the held input (a stepper on the sample grid needs none); numerics.integrator
// lists these names in this order
struct StepperEntry {
  const char* name;
  std::unique_ptr<Stepper> (*make)(const Sampling& sampling, const Numerics& numerics);
  bool split;
};
const std::vector<StepperEntry>& Steppers();

// run one trial with the integrator the numerics select; throws SolverFailure
TrialResult SimulateTrial(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                          const TrialInput& input = {});

// the two integrators, callable directly
TrialResult RunCvode(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                     const TrialInput& input);
TrialResult RunRk4(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                   const TrialInput& input);

}  // namespace gearilc
