#pragma once
// CF-ILC between the trials of a real rig: the learner of `gearsim run`, fed with what the
// rig measured instead of what the plant computed. A session starts before the baseline;
// each Report takes one measured trial (every mesh's DTE record on the learning grid,
// optionally its mesh force and its contact measures), judges it exactly as `gearsim run`
// judges a simulated one, and proposes the next input of every actuator. A session is
// rebuilt by replaying its reports (the learner is deterministic), so a rig folder needs no
// learner state of its own.
//
// The learner is the one `gearsim run` takes for the config: the single-channel supervisor
// on the learning mesh's line of action, or, for a drivetrain with actuators or several
// channels, the multi-channel one (experiments/multichannel.hpp), its gains from the
// config's linearised drivetrain. Its feedback is each mesh's recorded DTE less the mesh's
// bias (the DTE at rest, its TE taken out), as `gearsim run` forms it from the true DTE.
//
// What the record does not carry is estimated, and the trial says so. Without a mesh's force:
//   - the paper's pair: the relative motion's balance m_eq x'' = F_load + u - F_mesh (x'' the
//     record's central second difference, F_load the config's load at the task's speed, m_eq
//     the mesh's equivalent mass), out of contact (0) where it is below 5 % of the load;
//   - a drivetrain's mesh (whose bodies shafts and other meshes also push, so no balance of
//     the one mesh closes): the mesh's contact law (Eq. 5-14) at the recorded DTE and its
//     central difference, the stiffness and TE at the task's mesh phase.
// Without the contact measures: contact where that force (measured, or the pair's estimate)
// is positive, or where the drivetrain mesh's contact law puts it (on either flank), and the
// peak of the force.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/experiments/learning.hpp"
#include "gearilc/learner/multichannel.hpp"

namespace gearilc {

class Drivetrain;

// one mesh's record on the learning grid (task.horizon_s x rate + 1 samples)
struct RigMeshRecord {
  std::vector<double> dte_um;    // the dynamic transmission error x_rel, um (as trace.h5's dte_um)
  std::vector<double> force_kN;  // the mesh force, kN; empty: estimated
};

// one trial as the rig measured it: one record per mesh of the config, in its order
struct RigRecord {
  std::vector<RigMeshRecord> meshes;
};

// one mesh's contact measures in a trial, where the rig has them (else estimated)
struct RigMeasures {
  double contact_loss_pct = 0;
  long reengagements = 0;
  double mesh_force_peak_kN = 0;
};

struct RigTrial {
  int trial = 0;  // 0: the baseline
  TrialMetrics metrics;               // the learning mesh's, with every mesh's for a drivetrain
  std::vector<bool> force_measured;   // per mesh
  bool measures_given = false;
  learner::Decision decision;  // trial >= 1
  learner::Signals u_exec;     // the input it ran, per input column ([0]: zeros)
  bool AllForcesMeasured() const;
};

class RigSession {
 public:
  // the learner `gearsim run` takes for the problem (std::invalid_argument with the reason
  // for a problem the rig cannot run: measurement.dte other than true)
  explicit RigSession(const LearningProblem& problem);
  std::size_t samples() const { return n_; }
  int next_trial() const { return static_cast<int>(trials_.size()); }
  // the meshes a record carries, in the config's order: one unnamed ("") for the paper's pair
  // and for a drivetrain of one mesh (its columns unprefixed), else each mesh's name
  const std::vector<std::string>& meshes() const { return mesh_names_; }
  // the input columns after t_s: u_kN for the learning mesh's line of action, or one per
  // actuator of the config ("<name>.u_kN" on a line of action, "<name>.T_N_m" on a body);
  // an actuator no channel drives stays 0
  const std::vector<std::string>& input_columns() const { return input_columns_; }
  // the multi-channel learner (a drivetrain with actuators or several channels), else the
  // single-channel one on the learning mesh
  bool multi_channel() const { return multi_; }
  // the input the rig runs next, per column: zeros for the baseline, then the learner's proposal
  const learner::Signals& NextInputs() const { return next_; }
  // judge the trial that ran NextInputs(); measures: none (estimated) or one per mesh
  // (std::invalid_argument for a record of the wrong shape or with a value that is not
  // finite, naming the mesh and the sample)
  const RigTrial& Report(const RigRecord& record, const std::vector<RigMeasures>& measures);
  const std::vector<RigTrial>& trials() const { return trials_; }
  // the scores of every trial j >= 1 against the baseline and the representatives, as
  // `gearsim run` picks them among the retained trials (the multi-channel learner: the means
  // over the meshes of each mesh's scores against its own baseline, as `gearsim run` gives
  // them; the single-channel one: the learning mesh's)
  std::vector<learner::Scores> Scores() const;
  learner::Selection Select(const std::vector<learner::Scores>& scores) const;  // scores: Scores()

  // the window metrics of a record that ran the inputs u (per column; and of the measures,
  // where given)
  TrialMetrics MetricsOf(const RigRecord& record, const std::vector<RigMeasures>& measures,
                         const learner::Signals& u) const;

 private:
  void CheckRecord(const RigRecord& record, const std::vector<RigMeasures>& measures) const;
  std::vector<double> EstimatedPairForce(const std::vector<double>& dte_um, const std::vector<double>& u_kN) const;
  void EstimatedMeshForce(int mesh, const std::vector<double>& dte_um, std::vector<double>* F_N,
                          std::vector<int>* I_c) const;

  LearningProblem problem_;
  bool multi_ = false;
  std::size_t n_ = 0;
  std::vector<std::string> mesh_names_, input_columns_;
  std::vector<int> channel_column_;  // the multi-channel learner's channel c drives column channel_column_[c]
  std::vector<double> bias_um_;      // per mesh: the zero of its DTE feedback
  std::shared_ptr<const Drivetrain> plant_;  // a drivetrain's model (its meshes' contact laws)
  std::optional<learner::Supervisor> single_;
  std::optional<learner::MultiSupervisor> multi_sup_;
  std::vector<RigTrial> trials_;
  learner::Signals next_;
};

}  // namespace gearilc
