#pragma once
// CF-ILC with several channels on a drivetrain (docs/model.md, "Several channels"): each
// channel drives one actuator (a line-of-action force or a body torque, through its own
// delay, lag and rate limit) and learns from the meshes' DTE, the true one or an estimate
// from quantised body encoders; the channels run in parallel or jointly
// (learner/multichannel.hpp). RunLearning takes this path for a problem whose
// MultiChannel() holds; the single-channel learner is untouched.

#include <string>
#include <vector>

#include "gearilc/experiments/learning.hpp"
#include "gearilc/model/drivetrain.hpp"

namespace gearilc {

// a channel resolved against the drivetrain: its actuator's input index and kind, its
// feedback mesh and bounds in the actuator's unit (its dynamics: control.actuators[], ActuatorInputs)
struct ResolvedChannel {
  std::string actuator;
  int input = 0;        // the model's input index (the actuator's place in actuators)
  bool torque = false;  // a torque actuator (N m), else a line-of-action force (kN)
  int feedback_mesh = 0;
  learner::ChannelBounds bounds;
  const char* unit() const { return torque ? "N m" : "kN"; }
};
std::vector<ResolvedChannel> ResolveChannels(const LearningProblem& problem);
// every channel moves its feedback mesh (its gain there is not 0); the key and a sentence
std::optional<Invalid> CheckChannelGains(const LearningProblem& problem);

// H (meshes x channels): each mesh's DTE per unit of each channel's input, in um per kN or um
// per N m, the in-phase (real) part of the linearised drivetrain's response at f_Hz
// (Drivetrain::FrequencyGain; 0: the static gain)
learner::Matrix GainMatrix(const Drivetrain& plant, const std::vector<ResolvedChannel>& channels, double f_Hz);

// the same matrix identified by finite differences on the nonlinear model: the baseline trial
// and, per channel, one trial with the input amplitude[c] cos(2 pi f t) (its unit) on the
// learning window's raised cosine; H[m][c] = the in-phase part of the change of mesh m's DTE
// over the window's plateau, sum(dy cos) / (amplitude sum(w cos^2))
learner::Matrix IdentifyGains(const LearningProblem& problem, const std::vector<double>& amplitude, double f_Hz);

// the trial input that drives actuator actuators[i] of the actuators section with commands[i]
// (in its unit: kN on a line of action, N m on a body), each through its control.actuators[]
// dynamics; the actuators not named stay 0 (a drivetrain with an actuators section)
TrialInput ActuatorInputs(const LearningProblem& problem, const std::vector<int>& actuators,
                          const learner::Signals& commands);

// the trial input of every channel's input (each through its actuator's dynamics)
TrialResult SimulateChannels(const LearningProblem& problem, const HybridSystem& plant,
                             const std::vector<ResolvedChannel>& channels, const learner::Signals& u,
                             const Numerics& numerics);

// mesh m's DTE feedback as the learner sees it in trial j (um, its bias taken out): the model's
// deflection with the measurement noise, or the encoder estimate
//   y = 1e6 [r_p (th_p - th_p(0)) - r_g (th_g - th_g(0)) + delta(0) - bias]
// from each body's quantised angle th = D (floor((theta + z + n) / D) + 1/2) - z, D = 2 pi /
// counts, z the encoder's zero (stream (seed, body)), n its Gaussian noise (stream (seed, 1000
// + 64 j + body)), delta(0) the start's deflection the model gives
std::vector<double> MeshFeedback(const LearningProblem& problem, const Drivetrain& plant, const Trace& trace, int mesh,
                                 int trial);

// the joint scores of learning trials t = 0 .. T-1 (trial numbers ids[t]) against the
// baseline, as `gearsim run` scores a multi-channel run: each mesh's scores against its own
// baseline, their mean over the meshes, the channels' mean input cost (inputs[t][c]: channel
// c's executed input in trial t, normalised over the retained trials channel by channel), and
// the representatives among the retained trials
struct JointScores {
  std::vector<learner::Scores> joint;                  // per trial
  std::vector<std::vector<learner::Scores>> per_mesh;  // per trial, per mesh
  learner::Selection selection;
};
JointScores ScoreJointly(const LearningProblem& problem, const learner::LowPass& lowpass, const TrialMetrics& baseline,
                         const std::vector<const TrialMetrics*>& trials, const std::vector<int>& ids,
                         const std::vector<std::vector<const std::vector<double>*>>& inputs,
                         const std::vector<bool>& retained);

LearningRun RunMultiChannelLearning(const LearningProblem& problem, bool check);

}  // namespace gearilc
