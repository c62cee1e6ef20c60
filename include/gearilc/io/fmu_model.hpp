#pragma once
// The plant as an FMI 2.0 co-simulation model: its variables (the config's plant keys as
// parameters, one input per actuator, the outputs per mesh) and one instance's life
// (parameters set, initialised at t = 0, stepped on the sampling grid). The FMU's shared
// library (apps/fmu) maps the FMI functions onto FmuModel, and gearsim fmu (io/fmu_archive)
// writes modelDescription.xml from the same FmuVariables, so the two cannot disagree.
//
// The input is held on the config's sampling grid (as a rig's actuator is sampled): a
// communication step is a whole number of samples; inside it gearsim's own integrator
// locates every contact event, as in gearsim run.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/io/config.hpp"

namespace gearilc {

enum class FmuCausality { kParameter, kInput, kOutput };
enum class FmuType { kReal, kInteger };
// what an output reports, at the communication point, of its mesh
enum class FmuQuantity { kNone, kDte, kMeshForce, kContact, kContactLosses, kReengagements };

struct FmuVariable {
  std::string name;             // contact.half_backlash_um, u_kN, stage1.dte_um
  unsigned value_reference = 0;  // its index in FmuVariables
  FmuCausality causality = FmuCausality::kOutput;
  FmuType type = FmuType::kReal;
  std::string unit;             // UDUNITS spelling ("um", "kN", "N m"); "" for a flag or a count
  std::string description;
  double start = 0.0;           // a parameter's config value, an input's 0
  int mesh = -1;                // an output's mesh (-1: the paper's pair)
  FmuQuantity quantity = FmuQuantity::kNone;
  double to_kilo = 1.0;         // an input: its value in the held input's kilo-units (N m: 1e-3)
};

// the variables of a config in value-reference order: parameters (every numeric key of the
// plant's sections: the model, task, grid and numerics, not the experiments' or writers'),
// the inputs (u_kN, or one per listed actuator: <name>.u_kN on a line of action, <name>.T_N_m
// on a body), the outputs (dte_um, mesh_force_kN, contact, contact_losses, reengagements;
// each prefixed by its mesh's name in a drivetrain of several meshes)
std::vector<FmuVariable> FmuVariables(const Config& config);

// why a config cannot be an FMU (nullopt: it can): a feedback law or an actuator's dynamics
// between the input and the plant (the FMU's input is the applied force)
std::optional<Invalid> FmuRefusal(const Config& config);

// one FMU instance
class FmuModel {
 public:
  // the config the FMU carries; throws ConfigError (also for FmuRefusal)
  FmuModel(std::string yaml_text, std::string source_name);
  ~FmuModel();
  const std::vector<FmuVariable>& variables() const { return vars_; }
  // the carried config, with the parameters set applied once they have been (Initialize, or
  // an output read before it)
  const Config& config() const;

  // a parameter before Initialize, an input at any time; throws std::invalid_argument
  void Set(unsigned value_reference, double value);
  // an output before Initialize is sample 0 of the trial the parameters set so far describe
  // (throws ConfigError for a bad parameter)
  double Get(unsigned value_reference) const;
  // apply the parameters set (as --set overrides, checked as a file is) and build the plant
  // at t = 0; stop_time_s > 0 is checked against the task's horizon; throws ConfigError
  void Initialize(double stop_time_s);
  bool initialized() const { return initialized_; }
  // one communication step from t_s (the current time) over h_s (whole samples); throws
  // std::invalid_argument for a step off the grid or past the horizon, SolverFailure
  void DoStep(double t_s, double h_s);
  double time_s() const;
  // back to the instantiated state: parameters at their start values, inputs 0
  void Reset();

 private:
  struct Session;
  std::unique_ptr<Session> Build() const;  // the plant and trial of the parameters set
  std::vector<double> HeldInputs() const;  // the inputs' values in the held input's kilo-units

  std::string yaml_, source_;
  Config carried_;
  std::vector<FmuVariable> vars_;
  std::vector<double> values_;  // parameters' and inputs' values, by value reference
  mutable std::unique_ptr<Session> trial_;  // built at Initialize, or earlier for an output read
  bool initialized_ = false;
};

}  // namespace gearilc
