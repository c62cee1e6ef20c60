#pragma once
// What an experiment runs on: a trial problem (the plant, its task and grid, the integrator's
// numerics, the force channel) and a learning problem (a trial problem, the learner and the
// noise on its feedback). Each part is its own stage's options; the config file's Config
// (io/config.hpp) is a learning problem plus the options of the experiments and the writers,
// so a Config is passed wherever a problem is asked for. An experiment takes its problem and
// its own options, never the whole config.

#include <cstddef>
#include <optional>
#include <string>

#include "gearilc/experiments/channel_options.hpp"
#include "gearilc/experiments/control_options.hpp"
#include "gearilc/experiments/options.hpp"
#include "gearilc/learner/options.hpp"
#include "gearilc/model/drivetrain.hpp"
#include "gearilc/model/invalid.hpp"
#include "gearilc/model/params.hpp"

namespace gearilc {

// one trial: the paper's pair (gear, terms) or a drivetrain, the task, the grid and windows,
// the integrator's numerics and its --check repeat, and the force channel
struct TrialProblem {
  GearParams gear;
  ModelTerms terms;
  Task task;
  Sampling sampling;
  Windows windows;
  Numerics numerics;
  CheckOptions check;
  ControlOptions control;       // the force channel: feedback u_fb and the actuator
  DrivetrainParams drivetrain;  // empty: the paper's pair of gear and terms

  // what relates the parts to each other (the model's own checks, the task against the grid,
  // the windows against the horizon, the force channel); the key path and a sentence, or
  // nullopt. Each value's own range is the config key table's: a problem from a Config the
  // loader read (or Validate passed) is in range.
  std::optional<Invalid> Check() const;
  // the listed actuators against the pair, the force channel and their bounds
  std::optional<Invalid> CheckActuators() const;
  // the mesh the flat signals and the learner belong to: the pair's gear, or the
  // drivetrain's controlled mesh (learning.mesh, default the first)
  const GearParams& ControlledGear() const {
    if (drivetrain.empty()) return gear;
    const int m = drivetrain.controlled_mesh.empty() ? 0 : drivetrain.MeshIndex(drivetrain.controlled_mesh);
    return drivetrain.meshes[static_cast<std::size_t>(m < 0 ? 0 : m)].params;
  }
};

// the memory rule's budget for the records a learning run keeps (learning.hpp)
inline constexpr std::size_t kKeptRecordBytes = std::size_t{256} << 20;

// a CF-ILC learning run: its trial problem, the learner's options and the feedback's noise
struct LearningProblem : TrialProblem {
  learner::Options learning;
  NoiseOptions noise;
  ChannelsOptions channels;        // several channels and their coordination (default: one)
  MeasurementOptions measurement;  // the true DTE, or encoders
  TaskVariation variation;         // the task's trial-to-trial variation (default: none)
  LearningDomain domain = LearningDomain::kTime;
  // the bytes of records a run keeps (the memory rule, learning.hpp): not a config key, as it
  // changes no figure, only what is simulated again when written
  std::size_t kept_record_bytes = kKeptRecordBytes;

  // several channels, listed actuators or encoders: the multi-channel learner (else today's)
  bool MultiChannel() const {
    return !channels.channels.empty() || !drivetrain.actuators.empty() || measurement.dte != DteSource::kTrue ||
           channels.coordination == learner::Coordination::kJoint;
  }

  // the trial problem's checks, then the learner's options and its window on the grid, and
  // the memory a run of learning.trials keeps
  std::optional<Invalid> Check() const;
  // the channels' actuators and meshes, and what several channels or encoders need
  std::optional<Invalid> CheckChannels() const;
};

// the experiments whose figures are judged against one task (compare, perturb, sweep,
// sensitivity, rig): a varied task (task.variation) would mix the task's change into them;
// the named experiment's refusal, or nullopt
std::optional<Invalid> CheckOneTask(const LearningProblem& problem, const std::string& experiment);

// throws ConfigError ("key.path: message") when a check found a problem: the guard of every
// experiment's entry point, on its problem and on its own options
void RequireValid(const std::optional<Invalid>& check);
inline void RequireValid(const TrialProblem& problem) { RequireValid(problem.Check()); }
inline void RequireValid(const LearningProblem& problem) { RequireValid(problem.Check()); }

}  // namespace gearilc
