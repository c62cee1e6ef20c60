#pragma once
// CF-ILC between the trials of a real rig: the learner of `gearsim run`, fed with what the
// rig measured instead of what the plant computed. A session starts before the baseline;
// each Report takes one measured trial (its DTE record on the learning grid, optionally its
// mesh force and its contact measures), judges it exactly as `gearsim run` judges a
// simulated one, and proposes the next input. A session is rebuilt by replaying its reports
// (the learner is deterministic), so a rig folder needs no learner state of its own.
//
// What the record does not carry is estimated, and the trial says so. Without the force: the
// relative motion's balance m_eq x'' = F_load + u - F_mesh of the learning mesh (x'' the
// record's central second difference, F_load the config's load at the task's speed, m_eq
// the mesh's equivalent mass), out of contact (0) where it is below 5 % of the load; without
// the contact measures: contact where that force (measured or estimated) is positive, and
// the peak of it.

#include <optional>
#include <string>
#include <vector>

#include "gearilc/experiments/learning.hpp"

namespace gearilc {

// one trial as the rig measured it, on the learning grid (task.horizon_s x rate + 1 samples)
struct RigRecord {
  std::vector<double> dte_um;    // the dynamic transmission error x_rel, um (as trace.h5's dte_um)
  std::vector<double> force_kN;  // the mesh force, kN; empty: estimated
};

// the contact measures of a trial, where the rig has them (else estimated)
struct RigMeasures {
  double contact_loss_pct = 0;
  long reengagements = 0;
  double mesh_force_peak_kN = 0;
};

struct RigTrial {
  int trial = 0;  // 0: the baseline
  TrialMetrics metrics;
  bool force_measured = false, measures_given = false;
  learner::Decision decision;        // trial >= 1
  std::vector<double> u_exec_kN;     // the input it ran ([0]: zeros)
};

class RigSession {
 public:
  // a single-channel learner on the line of action of the learning mesh (std::invalid_argument
  // otherwise, with the reason)
  explicit RigSession(const LearningProblem& problem);
  std::size_t samples() const { return n_; }
  int next_trial() const { return static_cast<int>(trials_.size()); }
  // the input the rig runs next: zeros for the baseline, then the learner's proposal
  const std::vector<double>& NextInput() const { return next_; }
  // judge the trial that ran NextInput() (std::invalid_argument for a record of the wrong
  // length or with a value that is not finite, naming the sample)
  const RigTrial& Report(const RigRecord& record, const std::optional<RigMeasures>& measures);
  const std::vector<RigTrial>& trials() const { return trials_; }
  // the scores of every trial j >= 1 against the baseline and the representatives, as
  // `gearsim run` picks them among the retained trials
  std::vector<learner::Scores> Scores() const;
  learner::Selection Select(const std::vector<learner::Scores>& scores) const;  // scores: Scores()

  // the window metrics of a record that ran the input u_kN (and of the measures, where given)
  TrialMetrics MetricsOf(const RigRecord& record, const std::optional<RigMeasures>& measures,
                         const std::vector<double>& u_kN) const;

 private:
  RigSession(const LearningProblem& problem, const HybridSystem& system);
  LearningProblem problem_;
  std::size_t n_ = 0;
  double x_bias_m_ = 0;
  learner::Supervisor sup_;
  std::vector<RigTrial> trials_;
  std::vector<double> next_;
};

}  // namespace gearilc
