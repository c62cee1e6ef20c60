#pragma once
// The CF-ILC experiment: baseline trial 0, then the configured learning trials on the
// plant, each judged by the supervisor, then representative selection. With
// options.rollback = false it is the matched no-rollback comparator of section 3.5.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/learner.hpp"

namespace gearilc {

// one executed trial j >= 1 and what the supervisor made of it
struct LearningTrial {
  int trial = 0;
  learner::Decision decision;
  TrialMetrics metrics;
  SolverStats stats;
  double input_peak_kN = 0, input_max_step_kN = 0;
  bool bounds_ok = true;  // the executed input, checked on the output
  learner::Scores scores;  // several meshes: the joint scores (docs/model.md)
  std::optional<ConvergenceReport> check;  // the same input at tightened tolerances (--check)
  // several channels: each channel's executed input against its bounds, in its unit
  struct ChannelActivity {
    double peak = 0, max_step = 0;
    double amplitude_active_pct = 0;  // samples at u_min or u_max
    double increment_active_pct = 0;  // sample steps at du_max
    bool bounds_ok = true;
  };
  std::vector<ChannelActivity> channels;
  std::vector<learner::Scores> mesh_scores;  // several channels: every mesh's scores against its baseline
  // a varied task (task.variation): the trial's own task, and the metrics of that task run
  // without an input (its uncontrolled twin: what the input is judged against in a study)
  std::optional<Task> task;
  std::optional<TrialMetrics> uncontrolled;
};

// The memory rule: a learning run keeps what the learner and the selection need for every
// trial (metrics, decisions, scores, the executed input) and the sample times; of the records
// (trace and events), the baseline's and those of at most kKeptRecords further trials, the
// first ones to come, while together they fit in the problem's kept_record_bytes (by default
// kKeptRecordBytes, 256 MiB; `run --kept-records-mib`). A record that does not fit
// is dropped once judged (the baseline's once the learner has read it). RestoreRecords and
// SimulateRecord simulate a dropped record again from its executed input, bit for bit the one
// dropped (the integrator is deterministic), so a run of 100 trials holds about what a run of
// 10 does, a long horizon's run holds about one trial in flight, and writing a record costs
// at most its re-simulation.
inline constexpr int kKeptRecords = 10;

struct LearningRun {
  // the baseline's metrics, check, stats and events; its trace is results[0]'s (a run holds
  // one copy of the baseline's record, not two, and none when the memory rule dropped it)
  TrialOutcome baseline;
  std::vector<double> t_s;                      // the sample times every trial's input is held on
  std::vector<LearningTrial> trials;            // j = 1 .. trials
  std::vector<std::vector<double>> u_exec_kN;   // [j] the executed input of trial j ([0] = 0)
  std::vector<TrialResult> results;             // [j] the record of trial j ([0] = baseline); see Dropped
  std::vector<bool> dropped;                    // [j] the record was dropped (the memory rule; [0] too)
  learner::Selection selection;
  std::vector<int> rejected;                    // trials rolled back
  long unsafe_executed = 0, unsafe_retained = 0;  // the audit
  // the terminal learning state: metrics of the last retained trial
  int terminal_trial = 0;
  bool rollback = true;
  // several channels (LearningProblem::MultiChannel): each channel and its executed input per
  // trial, the meshes it learns on, and the gains; empty for the single-channel learner,
  // whose executed input is u_exec_kN alone (u_exec_kN is channel 0's input, in its unit)
  struct Channel {
    std::string actuator, unit, feedback_mesh;  // unit: "kN" or "N m"
    learner::ChannelBounds bounds;
    std::vector<std::vector<double>> u_exec;  // [j] ([0] = 0)
  };
  std::vector<Channel> channels;
  std::vector<std::string> mesh_names;
  learner::Coordination coordination = learner::Coordination::kParallel;
  learner::Matrix H;  // meshes x channels: um of each mesh's DTE per unit of each channel's input
  learner::Matrix G;  // channels x meshes: the update's gains, unit per um

  // the window metrics of trial j (0: the baseline)
  const TrialMetrics& MetricsOf(int j) const {
    return j == 0 ? baseline.metrics : trials[static_cast<std::size_t>(j - 1)].metrics;
  }
  bool Dropped(int j) const { return dropped[static_cast<std::size_t>(j)]; }
};

// the bookkeeping of one judged trial, the same for one channel and several: the audit, the
// rejected or the terminal trial, and the memory rule (its record kept while the kept ones
// fit, else dropped now it is judged); the budget counts the records kept so far
struct RecordBudget {
  std::size_t limit_bytes = kKeptRecordBytes;  // the problem's kept_record_bytes
  int kept = 0;
  std::size_t bytes = 0;
};
// the bytes a trial's record holds: every sampled signal and the events
std::size_t RecordBytes(const TrialResult& record);
// the baseline's record as results[0]: its trace moved out of run->baseline.result (or a
// replay's results[0], simulated again if the replay dropped it), its events and stats
// copied; its sample times kept as run->t_s
void KeepBaselineRecord(const LearningProblem& problem, LearningRun* run, const LearningRun* replay);
// the memory rule on the baseline's record, once the learner has read it: counted in the
// budget's bytes while it fits, dropped otherwise
void JudgeBaselineRecord(RecordBudget* budget, LearningRun* run);
void RecordJudgedTrial(LearningTrial trial, TrialResult record, std::size_t record_bytes, RecordBudget* budget,
                       LearningRun* run);

// a trial's record simulated again from its executed input (what the memory rule dropped)
TrialResult SimulateRecord(const TrialProblem& problem, const std::vector<double>& u_exec_kN);
// trial j's record of a run simulated again from its executed inputs (every channel's); j = 0,
// the baseline, as the run simulated it (with no input on one channel, zeros on several)
TrialResult SimulateRecord(const LearningProblem& problem, const LearningRun& run, int j);
// drop trial j's record (its trace and events; its stats stay), as the memory rule does
void DropRecord(int j, LearningRun* run);
// simulate the dropped records of the given trials again (the others are left as they are;
// 0 is the baseline)
void RestoreRecords(const LearningProblem& problem, const std::vector<int>& trials, LearningRun* run);

// the DTE feedback the learner sees for trial j: y = dte_um - x_bias_um (x_rel 1e6 less x_bias 1e6), plus white
// noise uniform in +-noise.amplitude_um drawn from the stream (noise.seed, j)
std::vector<double> MeasuredFeedback(const Trace& trace, double x_bias_m, const NoiseOptions& noise, int trial);

// trial j's task (0: the baseline): the problem's, varied by problem.variation (the same
// factors for the same seed and j; the problem's own task when the variation is off)
Task TrialTask(const LearningProblem& problem, int trial);
// the drive's rigid angle of a task at every grid sample 0 .. n - 1
std::vector<double> TaskAngles(const Task& task, const Sampling& sampling, std::size_t n);
// values given at increasing angles, linearly interpolated at the angles `at` (held beyond
// the ends): a record resampled from one trial's angles onto another's
std::vector<double> ResampleByAngle(const std::vector<double>& values, const std::vector<double>& angles,
                                    const std::vector<double>& at);
// performance measures of a trial in the learner's terms
learner::Performance PerformanceOf(const TrialMetrics& m);
learner::TrialMeasures MeasuresOf(const TrialMetrics& m);

// run the learning; throws SolverFailure if any trial cannot be integrated. With check,
// every trial (the baseline and each executed input) is repeated at tightened tolerances.
// replay: a finished run of the same problem (with rollback). Its baseline is reused, and
// its trials are replayed through the supervisor instead of simulated again for as long as
// the two runs cannot differ: up to and including its first rejected trial (the executed
// input of that trial is the same in both; only the verdict differs). The replayed inputs
// are checked bit for bit against the recorded ones.
LearningRun RunLearning(const LearningProblem& problem, bool check = false,
                        const LearningRun* replay = nullptr);

}  // namespace gearilc
