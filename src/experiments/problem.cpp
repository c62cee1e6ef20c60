#include "gearilc/experiments/problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/multichannel.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/model/drivetrain.hpp"
#include "gearilc/learner/window.hpp"
#include "gearilc/model/disturbance.hpp"
#include "gearilc/model/mesh_model.hpp"

namespace gearilc {

namespace {

// "0.2 s": a time as a message shows it
std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", t);
  return buf;
}

}  // namespace

std::optional<Invalid> TrialProblem::Check() const {
  // the paper's pair, or the drivetrain and each mesh (a mesh's paths are its own)
  if (drivetrain.empty()) {
    if (auto bad = gear.Check()) return bad;
    if (auto bad = CheckMeshModel(gear)) return bad;
  } else {
    if (auto bad = drivetrain.Check()) return bad;
    for (std::size_t i = 0; i < drivetrain.meshes.size(); ++i)
      if (auto bad = CheckMeshModel(drivetrain.meshes[i].params))
        return Invalid{MeshKeyPath(i, bad->key), bad->message};
    // a planetary structure's rigid motion is found as the drivetrain is built
    if (drivetrain.Planetary()) {
      try {
        Drivetrain check(DrivetrainOf(*this), task);
      } catch (const std::invalid_argument& e) {
        return Invalid{"drivetrain.bearings", e.what()};
      }
    }
  }
  for (std::size_t i = 0; i < gear.disturbance.size(); ++i)
    if (auto bad = LoadDisturbance::CheckTerm(gear.disturbance[i], "load.disturbance[" + std::to_string(i) + "]"))
      return bad;
  if (auto bad = task.Check()) return bad;
  if (auto bad = sampling.Check(task)) return bad;
  if (auto bad = windows.Check(task, sampling)) return bad;
  if (auto bad = numerics.Check(sampling)) return bad;
  if (auto bad = CheckControl(control)) return bad;
  if (auto bad = CheckActuators()) return bad;
  return std::nullopt;
}

std::optional<Invalid> TrialProblem::CheckActuators() const {
  const auto& listed = drivetrain.actuators;
  if (listed.empty()) return std::nullopt;
  if (drivetrain.empty())
    return Invalid{"actuators", "needs a drivetrain section: the paper's pair has its one line-of-action channel (write "
                                "the pair as a drivetrain, as configs/examples/drivetrain_nominal.yaml does)"};
  if (control.feedback.law != FeedbackLaw::kNone)
    return Invalid{"control.feedback", "acts through the default actuator only: with actuators listed, set it to none"};
  if (!control.actuator.ideal())
    return Invalid{"actuator.delay_samples", "the actuator section is the default actuator's: with actuators listed, "
                                             "give each one its delay_samples, bandwidth_Hz and rate limit"};
  if (control.actuators.size() != listed.size())
    return Invalid{"actuators", "each listed actuator needs its channel options (an internal inconsistency)"};
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const auto& o = control.actuators[i];
    const bool loa = listed[i].kind == DrivetrainActuator::Kind::kLineOfAction;
    const std::string at = "actuators[" + std::to_string(i) + "].";
    const double lo = loa ? o.u_min_kN : o.u_min_N_m, hi = loa ? o.u_max_kN : o.u_max_N_m;
    if (!(hi > lo)) return Invalid{at + (loa ? "u_max_kN" : "u_max_N_m"), "must exceed the lower bound"};
  }
  return std::nullopt;
}

std::optional<Invalid> LearningProblem::Check() const {
  if (auto bad = TrialProblem::Check()) return bad;
  if (auto bad = learning.Check()) return Invalid{"learning." + bad->field, bad->message};
  if (auto bad = CheckChannels()) return bad;
  // the learning window matters only where learning runs (--trials 0 is a baseline study)
  if (learning.trials > 0) {
    char window[96];
    std::snprintf(window, sizeof window, "the learning window [%g, %g] s", learning.window_start_s,
                  learning.window_end_s);
    if (!(learning.window_start_s < task.horizon_s))
      return Invalid{"learning.window_start_s", window + (" starts past the horizon " + Seconds(task.horizon_s))};
    if (!(learning.window_end_s <= task.horizon_s))
      return Invalid{"learning.window_end_s", window + (" ends past the horizon " + Seconds(task.horizon_s))};
    // the window must weigh at least one grid sample, or learning silently does nothing
    const double fs = sampling.rate_Hz;
    const long k0 = std::max(0L, static_cast<long>(std::floor(learning.window_start_s * fs)));
    const long k1 = static_cast<long>(std::ceil(learning.window_end_s * fs));
    long held = 0;
    for (long k = k0; k <= k1 && held == 0; ++k)
      if (learner::RaisedCosine(static_cast<double>(k) / fs, learning.window_start_s, learning.window_end_s,
                                learning.window_ramp_s) > 0.0)
        ++held;
    if (held == 0) {
      char msg[160];
      std::snprintf(msg, sizeof msg, "the learning window (%.9g, %.9g) s holds no sample of the %g Hz grid with a "
                    "nonzero weight: widen it", learning.window_start_s, learning.window_end_s, fs);
      return Invalid{"learning.window_end_s", msg};
    }
  }
  // a learning run keeps every trial's executed input (and at most 11 records: the memory
  // rule of docs/architecture.md), 8 bytes a sample: at most 4 GiB of them
  const double samples = sampling.SamplesOf(task);
  constexpr double kMaxInputSamples = 536870912.0;  // 2^29 x 8 bytes = 4 GiB
  if (samples * (learning.trials + 1) > kMaxInputSamples) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "a run of %d trials of %lld samples keeps their executed inputs, %.1f GiB; at "
                  "most 4 GiB (fewer trials, or a shorter horizon)", learning.trials + 1,
                  static_cast<long long>(samples), samples * (learning.trials + 1) * 8.0 / 1073741824.0);
    return Invalid{"learning.trials", msg};
  }
  // the task's variation and the angle domain: one channel, a task whose angle keeps growing
  if (variation.on() && task.profile == SpeedProfile::kTable)
    return Invalid{"task.variation.speed_sigma", "varies the three_stage and constant profiles (a table is the "
                                                 "user's own profile: vary it in the table)"};
  if ((variation.on() || domain == LearningDomain::kAngle) && MultiChannel())
    return Invalid{variation.on() ? "task.variation.speed_sigma" : "learning.domain",
                   "takes the single-channel learner (several channels, listed actuators or encoders are not "
                   "varied or angle-indexed yet)"};
  if (domain == LearningDomain::kAngle) {
    const bool forward = task.profile == SpeedProfile::kThreeStage
                             ? task.high_speed_rad_per_s > 0.0 && task.low_speed_rad_per_s > 0.0
                         : task.profile == SpeedProfile::kConstant
                             ? task.speed_rad_per_s > 0.0
                             : !task.table.empty() && task.table.front().speed_rad_per_s >= 0.0 &&
                                   std::all_of(task.table.begin() + 1, task.table.end(),
                                               [](const SpeedPoint& p) { return p.speed_rad_per_s > 0.0; });
    if (!forward)
      return Invalid{"learning.domain", "angle: the task's speed must stay above 0 after the start, so the angle "
                                        "grows and indexes the trial"};
  }
  return std::nullopt;
}

std::optional<Invalid> CheckOneTask(const LearningProblem& problem, const std::string& experiment) {
  if (!problem.variation.on()) return std::nullopt;
  return Invalid{"task.variation.speed_sigma", "varies the learning trials' task, and " + experiment +
                                                   "'s figures are judged against one task: set it to 0 (gearsim run "
                                                   "takes it)"};
}

std::optional<Invalid> LearningProblem::CheckChannels() const {
  if (!MultiChannel()) return std::nullopt;
  if (drivetrain.empty()) {
    const char* key = measurement.dte != DteSource::kTrue ? "measurement.dte"
                      : channels.channels.empty()               ? "learning.coordination"
                                                                : "learning.channels";
    return Invalid{key, "needs a drivetrain section (each mesh's bodies and their angles): write the pair as a "
                        "drivetrain, as configs/examples/drivetrain_nominal.yaml does"};
  }
  if (measurement.dte != DteSource::kTrue && control.feedback.law != FeedbackLaw::kNone)
    return Invalid{"control.feedback", "feeds back the true DTE: with measurement.dte other than true set it to none"};
  const auto& listed = drivetrain.actuators;
  for (std::size_t c = 0; c < channels.channels.size(); ++c) {
    const ChannelOptions& ch = channels.channels[c];
    const std::string at = "learning.channels[" + std::to_string(c) + "].";
    if (listed.empty()) return Invalid{at + "actuator", "names an actuator: list them in the actuators section"};
    if (drivetrain.ActuatorIndex(ch.actuator) < 0)
      return Invalid{at + "actuator", "'" + ch.actuator + "' is not an actuator of the actuators section"};
    for (std::size_t d = 0; d < c; ++d)
      if (channels.channels[d].actuator == ch.actuator)
        return Invalid{at + "actuator", "'" + ch.actuator + "' is driven by two channels"};
    if (!ch.feedback_mesh.empty() && drivetrain.MeshIndex(ch.feedback_mesh) < 0)
      return Invalid{at + "feedback_mesh", "'" + ch.feedback_mesh + "' is not a mesh of drivetrain.meshes"};
  }
  return CheckChannelGains(*this);
}

void RequireValid(const std::optional<Invalid>& check) {
  if (check) throw ConfigError(check->key + ": " + check->message);
}

}  // namespace gearilc
