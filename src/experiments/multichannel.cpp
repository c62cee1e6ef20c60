#include "gearilc/experiments/multichannel.hpp"

#include <algorithm>
#include <cmath>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/control.hpp"
#include "gearilc/experiments/random.hpp"

namespace gearilc {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

std::optional<Invalid> CheckChannelGains(const LearningProblem& p) {
  const Drivetrain plant(DrivetrainOf(p), p.task);
  const auto channels = ResolveChannels(p);
  const learner::Matrix H = GainMatrix(plant, channels, p.channels.gain_frequency_Hz);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    // zero: below 1e-9 of the mesh's own compliance to a force of the channel's unit there
    // (1e6 / k_m um per N; a torque at the mesh's pinion: / r_p)
    const int m = channels[c].feedback_mesh;
    const double own = 1e6 / plant.mesh(m).gear().mesh_stiffness_N_per_m *
                       (channels[c].torque ? 1.0 / plant.mesh(m).derived().base_radius_pinion_m : 1000.0);
    if (!(std::fabs(H[static_cast<std::size_t>(m)][c]) > 1e-9 * own))
      return Invalid{p.channels.channels.empty() ? std::string("actuators[0]")
                                                 : "learning.channels[" + std::to_string(c) + "].actuator",
                     "'" + channels[c].actuator + "' does not move its feedback mesh '" + plant.MeshName(m) +
                         "' at learning.gain_frequency_Hz (its gain there is 0; a torque that a speed source holds "
                         "statically moves the meshes only dynamically: give a frequency)"};
  }
  return std::nullopt;
}

std::vector<ResolvedChannel> ResolveChannels(const LearningProblem& p) {
  const DrivetrainParams& d = p.drivetrain;
  const int controlled = d.controlled_mesh.empty() ? 0 : d.MeshIndex(d.controlled_mesh);
  const auto& o = p.learning;
  auto of_actuator = [&](int a, const std::string& feedback) {
    ResolvedChannel c;
    c.input = a;
    if (d.actuators.empty()) {  // the default: the learning mesh's line of action, learning.u_*_kN
      c.actuator = "loa";
      c.feedback_mesh = controlled;
      c.bounds = {o.u_min_kN, o.u_max_kN, o.du_max_kN};
    } else {
      const DrivetrainActuator& act = d.actuators[static_cast<std::size_t>(a)];
      const ActuatorChannelOptions& ao = p.control.actuators[static_cast<std::size_t>(a)];
      c.actuator = act.name;
      c.torque = act.kind == DrivetrainActuator::Kind::kTorque;
      c.feedback_mesh = c.torque ? controlled : d.MeshIndex(act.mesh);
      c.bounds = c.torque ? learner::ChannelBounds{ao.u_min_N_m, ao.u_max_N_m, ao.du_max_N_m}
                          : learner::ChannelBounds{ao.u_min_kN, ao.u_max_kN, ao.du_max_kN};
    }
    if (!feedback.empty()) c.feedback_mesh = d.MeshIndex(feedback);
    return c;
  };
  std::vector<ResolvedChannel> out;
  if (p.channels.channels.empty()) out.push_back(of_actuator(0, ""));
  for (const auto& ch : p.channels.channels) out.push_back(of_actuator(d.ActuatorIndex(ch.actuator), ch.feedback_mesh));
  return out;
}

learner::Matrix GainMatrix(const Drivetrain& plant, const std::vector<ResolvedChannel>& channels, double f_Hz) {
  learner::Matrix H(plant.mesh_count(), std::vector<double>(channels.size(), 0.0));
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const auto g = plant.FrequencyGain(channels[c].input, kTwoPi * f_Hz);  // m per N or m per N m
    const double per_unit = channels[c].torque ? 1e6 : 1e9;               // um per N m, or um per kN
    for (std::size_t m = 0; m < g.size(); ++m) H[m][c] = g[m].real() * per_unit;
  }
  return H;
}

TrialResult SimulateChannels(const LearningProblem& problem, const HybridSystem& plant,
                             const std::vector<ResolvedChannel>& channels, const learner::Signals& u,
                             const Numerics& numerics) {
  if (problem.drivetrain.actuators.empty()) {
    // the default actuator: the force channel as the single-channel learner drives it
    TrialInput in;
    in.u_kN = u[0];
    return SimulateWithChannel(plant, problem.sampling, numerics, problem.control, in);
  }
  std::vector<int> actuators;
  for (const auto& c : channels) actuators.push_back(c.input);
  return SimulateTrial(plant, problem.sampling, numerics, ActuatorInputs(problem, actuators, u));
}

TrialInput ActuatorInputs(const LearningProblem& problem, const std::vector<int>& actuators,
                          const learner::Signals& commands) {
  const auto& listed = problem.drivetrain.actuators;
  TrialInput in;
  in.more_inputs.assign(listed.empty() ? 0 : listed.size() - 1, {});
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    const auto a = static_cast<std::size_t>(actuators[i]);
    std::vector<double> applied =
        Actuate(problem.control.actuators[a].dynamics, problem.sampling.rate_Hz, commands[i]);  // in its unit
    if (listed[a].kind == DrivetrainActuator::Kind::kTorque)
      for (double& v : applied) v /= 1000.0;  // N m -> kN m, the inputs' kilo-units
    if (a == 0) in.u_kN = std::move(applied);
    else in.more_inputs[a - 1] = std::move(applied);
  }
  return in;
}

std::vector<double> MeshFeedback(const LearningProblem& p, const Drivetrain& plant, const Trace& tr, int m, int trial) {
  const MeshTrace& mt = tr.meshes[static_cast<std::size_t>(m)];
  const double bias = plant.MeshBias(m);
  std::vector<double> y(tr.size());
  if (p.measurement.dte != DteSource::kEncoders) {
    // the single-channel feedback's stream for the first mesh, its own for each further one;
    // deflection: the TE taken out (x - e: the input moves x alone, so the gains are x's)
    const bool net = p.measurement.dte == DteSource::kDeflection;
    Random rng(p.noise.seed, static_cast<std::uint64_t>(trial) + (static_cast<std::uint64_t>(m) << 32));
    for (std::size_t k = 0; k < y.size(); ++k) {
      // the true DTE as a rig records it and as the single-channel feedback forms it: dte_um less
      // the bias in um (so a rig session fed the records gives these numbers to the bit)
      y[k] = net ? (mt.x_rel_m[k] - mt.e_m[k] - bias) * 1e6 : mt.x_rel_m[k] * 1e6 - bias * 1e6;
      if (p.noise.amplitude_um > 0.0) y[k] += p.noise.amplitude_um * (2.0 * rng.Uniform() - 1.0);
    }
    return y;
  }
  const auto& e = p.measurement.encoders;
  const DrivetrainMesh& dm = p.drivetrain.meshes[static_cast<std::size_t>(m)];
  const int bp = p.drivetrain.BodyIndex(dm.pinion), bg = p.drivetrain.BodyIndex(dm.gear);
  const double D = kTwoPi / static_cast<double>(e.counts_per_rev);
  auto read = [&](int body) {
    Random zero(e.seed, static_cast<std::uint64_t>(body));
    const double z = D * zero.Uniform();
    Random noise(e.seed, 1000 + 64 * static_cast<std::uint64_t>(trial) + static_cast<std::uint64_t>(body));
    const auto& theta = tr.bodies[static_cast<std::size_t>(body)].theta_rad;
    std::vector<double> th(theta.size());
    for (std::size_t k = 0; k < th.size(); ++k) {
      const double n = e.noise_rad > 0.0 ? e.noise_rad * noise.Normal() : 0.0;
      th[k] = D * (std::floor((theta[k] + z + n) / D) + 0.5) - z;
    }
    return th;
  };
  const std::vector<double> tp = read(bp), tg = read(bg);
  const double r_p = plant.mesh(m).derived().base_radius_pinion_m, r_g = plant.mesh(m).derived().base_radius_gear_m;
  const double start = mt.x_rel_m[0] - bias;
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = 1e6 * (r_p * (tp[k] - tp[0]) - r_g * (tg[k] - tg[0]) + start);
  return y;
}

learner::Matrix IdentifyGains(const LearningProblem& problem, const std::vector<double>& amplitude, double f_Hz) {
  RequireValid(problem);
  const Drivetrain plant(DrivetrainOf(problem), problem.task);
  const auto channels = ResolveChannels(problem);
  const std::size_t n = static_cast<std::size_t>(std::lround(problem.task.horizon_s * problem.sampling.rate_Hz)) + 1;
  const auto& o = problem.learning;
  const learner::Window w = learner::MakeWindow(n, problem.sampling.rate_Hz, o.window_start_s, o.window_end_s, o.window_ramp_s);
  const double fs = problem.sampling.rate_Hz;
  auto carrier = [&](std::size_t k) { return std::cos(kTwoPi * f_Hz * static_cast<double>(k) / fs); };
  // sum over the plateau of each mesh's DTE x the carrier, um
  auto plateau_means = [&](const TrialResult& r) {
    std::vector<double> sum(plant.mesh_count(), 0.0);
    for (std::size_t k = 0; k < n; ++k)
      if (w.plateau[k])
        for (std::size_t m = 0; m < sum.size(); ++m) sum[m] += r.trace.meshes[m].x_rel_m[k] * 1e6 * carrier(k);
    return sum;
  };
  double norm = 0.0;  // sum over the plateau of w cos^2
  for (std::size_t k = 0; k < n; ++k)
    if (w.plateau[k]) norm += w.w[k] * carrier(k) * carrier(k);
  const learner::Signals zero(channels.size(), std::vector<double>(n, 0.0));
  const std::vector<double> base = plateau_means(SimulateChannels(problem, plant, channels, zero, problem.numerics));
  learner::Matrix H(plant.mesh_count(), std::vector<double>(channels.size(), 0.0));
  for (std::size_t c = 0; c < channels.size(); ++c) {
    learner::Signals u = zero;
    for (std::size_t k = 0; k < n; ++k) u[c][k] = amplitude[c] * w.w[k] * carrier(k);
    const std::vector<double> moved = plateau_means(SimulateChannels(problem, plant, channels, u, problem.numerics));
    for (std::size_t m = 0; m < H.size(); ++m) H[m][c] = (moved[m] - base[m]) / (amplitude[c] * norm);
  }
  return H;
}

namespace {

LearningTrial::ChannelActivity Activity(const std::vector<double>& u, const learner::ChannelBounds& b) {
  LearningTrial::ChannelActivity a;
  a.peak = learner::MaxAbs(u);
  a.max_step = learner::MaxIncrement(u);
  long at_box = 0, at_step = 0;
  const double tol = 1e-12;
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (u[k] <= b.u_min + tol * std::max(1.0, std::fabs(b.u_min)) ||
        u[k] >= b.u_max - tol * std::max(1.0, std::fabs(b.u_max)))
      ++at_box;
    if (k > 0 && std::fabs(u[k] - u[k - 1]) >= b.du_max - tol * std::max(1.0, b.du_max)) ++at_step;
    if (u[k] < b.u_min - tol || u[k] > b.u_max + tol) a.bounds_ok = false;
  }
  if (a.max_step > b.du_max + tol) a.bounds_ok = false;
  a.amplitude_active_pct = u.empty() ? 0.0 : 100.0 * static_cast<double>(at_box) / static_cast<double>(u.size());
  a.increment_active_pct = u.size() < 2 ? 0.0 : 100.0 * static_cast<double>(at_step) / static_cast<double>(u.size() - 1);
  return a;
}

// every mesh's metrics of a trial (the flat figures are the controlled mesh's)
std::vector<const TrialMetrics*> PerMesh(const TrialMetrics& m) {
  std::vector<const TrialMetrics*> out;
  for (const auto& mm : m.meshes) out.push_back(&mm.metrics);
  return out;
}

// the joint scores of a run's trials (ScoreJointly), written into the run
void ScoreJoint(const LearningProblem& problem, const learner::LowPass& lp, LearningRun* run_out) {
  LearningRun& run = *run_out;
  std::vector<const TrialMetrics*> metrics;
  std::vector<std::vector<const std::vector<double>*>> inputs;
  std::vector<int> ids;
  std::vector<bool> retained;
  for (const LearningTrial& lt : run.trials) {
    metrics.push_back(&lt.metrics);
    inputs.emplace_back();
    for (const auto& c : run.channels) inputs.back().push_back(&c.u_exec[static_cast<std::size_t>(lt.trial)]);
    ids.push_back(lt.trial);
    retained.push_back(lt.decision.retained);
  }
  JointScores js = ScoreJointly(problem, lp, run.baseline.metrics, metrics, ids, inputs, retained);
  for (std::size_t t = 0; t < run.trials.size(); ++t) {
    run.trials[t].scores = js.joint[t];
    run.trials[t].mesh_scores = std::move(js.per_mesh[t]);
  }
  run.selection = js.selection;
}

}  // namespace

// each mesh against its own baseline, then the mean over the meshes; the input cost per
// channel, normalised over the retained trials channel by channel, then the mean over the
// channels; the representatives picked on them as for one channel
JointScores ScoreJointly(const LearningProblem& problem, const learner::LowPass& lp, const TrialMetrics& baseline,
                         const std::vector<const TrialMetrics*>& trials, const std::vector<int>& ids,
                         const std::vector<std::vector<const std::vector<double>*>>& inputs,
                         const std::vector<bool>& retained) {
  const auto& o = problem.learning;
  const auto base = PerMesh(baseline);
  const std::size_t M = base.size(), T = trials.size(), C = T == 0 ? 0 : inputs[0].size();
  JointScores out;
  out.joint.resize(T);
  out.per_mesh.resize(T);
  if (T == 0) return out;
  const auto steady = SamplesBetween(problem.windows.Effective(problem.task).steady_start_s, problem.task.horizon_s,
                                     problem.sampling, static_cast<long>(inputs[0][0]->size()));
  std::vector<std::vector<learner::Scores>> quality(C, std::vector<learner::Scores>(T));
  for (std::size_t t = 0; t < T; ++t) {
    const auto mesh = PerMesh(*trials[t]);
    learner::Scores joint;
    for (std::size_t m = 0; m < M; ++m) {
      const learner::Scores s = learner::Score(PerformanceOf(*base[m]), PerformanceOf(*mesh[m]), o.epsilon);
      out.per_mesh[t].push_back(s);
      const double wgt = 1.0 / static_cast<double>(M);
      joint.I_dte_rms += wgt * s.I_dte_rms;
      joint.I_force_rms += wgt * s.I_force_rms;
      joint.I_dte_p2p += wgt * s.I_dte_p2p;
      joint.I_force_p2p += wgt * s.I_force_p2p;
      joint.S_rms += wgt * s.S_rms;
      joint.S_p2p += wgt * s.S_p2p;
      joint.J_mid += wgt * s.J_mid;
    }
    for (std::size_t c = 0; c < C; ++c)
      learner::InputQuality(*inputs[t][c], lp, static_cast<std::size_t>(steady.begin), problem.sampling.rate_Hz,
                            &quality[c][t]);
    out.joint[t] = joint;
  }
  for (std::size_t c = 0; c < C; ++c) {
    std::vector<learner::Scores*> candidates, all;
    for (std::size_t t = 0; t < T; ++t) {
      all.push_back(&quality[c][t]);
      if (retained[t]) candidates.push_back(&quality[c][t]);
    }
    learner::NormaliseCost(candidates, all);
  }
  std::vector<int> chosen;
  std::vector<learner::Scores> cand;
  for (std::size_t t = 0; t < T; ++t) {
    learner::Scores& s = out.joint[t];
    double cu = 0.0, hf = 0.0, jerk = 0.0;
    for (std::size_t c = 0; c < C; ++c) {
      cu += quality[c][t].C_u / static_cast<double>(C);
      hf = std::max(hf, quality[c][t].u_hf_rms_kN);
      jerk = std::max(jerk, quality[c][t].jerk_rms_kN_per_s2);
    }
    s.C_u = cu;
    s.u_hf_rms_kN = C == 1 ? quality[0][t].u_hf_rms_kN : hf;  // several units: the largest, for show
    s.jerk_rms_kN_per_s2 = C == 1 ? quality[0][t].jerk_rms_kN_per_s2 : jerk;
    if (retained[t]) chosen.push_back(ids[t]), cand.push_back(s);
  }
  out.selection = learner::Select(chosen, cand, o.selection_rms_fraction);
  return out;
}

TrialResult SimulateRecord(const LearningProblem& problem, const LearningRun& run, int j) {
  if (run.channels.empty()) {
    TrialProblem p = problem;
    p.task = TrialTask(problem, j);  // a varied task's trial j (the problem's own task otherwise)
    // the baseline as RunTrial simulated it: no input at all (a row of zeros gives the same
    // bits today, in split coordinates or direct, but the restore makes the run's own call)
    if (j == 0) return SimulateWithChannel(*MakeSystem(p), p.sampling, p.numerics, p.control, TrialInput{});
    return SimulateRecord(p, run.u_exec_kN[static_cast<std::size_t>(j)]);
  }
  const Drivetrain plant(DrivetrainOf(problem), problem.task);
  learner::Signals u;
  for (const auto& c : run.channels) u.push_back(c.u_exec[static_cast<std::size_t>(j)]);
  return SimulateChannels(problem, plant, ResolveChannels(problem), u, problem.numerics);
}

LearningRun RunMultiChannelLearning(const LearningProblem& problem, bool check) {
  RequireValid(problem);
  const Drivetrain plant(DrivetrainOf(problem), problem.task);
  const auto& o = problem.learning;
  const std::size_t n = static_cast<std::size_t>(std::lround(problem.task.horizon_s * problem.sampling.rate_Hz)) + 1;
  const auto channels = ResolveChannels(problem);
  LearningRun run;
  run.rollback = o.rollback;
  run.coordination = problem.channels.coordination;
  for (std::size_t m = 0; m < plant.mesh_count(); ++m) run.mesh_names.push_back(plant.MeshName(static_cast<int>(m)));
  std::vector<std::string> channel_names;
  for (const auto& c : channels) {
    run.channels.push_back({c.actuator, c.unit(), run.mesh_names[static_cast<std::size_t>(c.feedback_mesh)], c.bounds,
                            {std::vector<double>(n, 0.0)}});
    channel_names.push_back(c.actuator);
  }
  run.H = GainMatrix(plant, channels, problem.channels.gain_frequency_Hz);
  std::vector<int> feedback;
  for (const auto& c : channels) feedback.push_back(c.feedback_mesh);
  std::vector<learner::ChannelBounds> bounds;
  for (const auto& c : channels) bounds.push_back(c.bounds);
  learner::MultiSupervisor sup(learner::MultiOperators(o, bounds, feedback, run.H, problem.channels.coordination,
                                                       problem.channels.joint_regularisation, n,
                                                       problem.sampling.rate_Hz),
                               run.mesh_names, channel_names);
  run.G = sup.operators().G;

  auto simulate = [&](const learner::Signals& u, const Numerics& numerics) {
    return SimulateChannels(problem, plant, channels, u, numerics);
  };
  auto feedback_of = [&](const Trace& tr, int j) {
    learner::Signals y;
    for (std::size_t m = 0; m < plant.mesh_count(); ++m) y.push_back(MeshFeedback(problem, plant, tr, static_cast<int>(m), j));
    return y;
  };
  auto measures_of = [](const TrialMetrics& tm) {
    std::vector<learner::TrialMeasures> out;
    for (const auto& mm : tm.meshes) out.push_back(MeasuresOf(mm.metrics));
    return out;
  };

  // trial 0: the baseline, no input on any channel
  const learner::Signals zero(channels.size(), std::vector<double>(n, 0.0));
  run.baseline.name = "baseline";
  run.baseline.result = simulate(zero, problem.numerics);
  run.baseline.metrics = MetricsOf(run.baseline.result, problem);
  if (check) {
    Numerics tight = problem.numerics.Tightened(problem.check.tighten_factor);
    run.baseline.check = CompareMetrics(run.baseline.metrics, MetricsOf(simulate(zero, tight), problem), problem.check);
  }
  sup.Start(feedback_of(run.baseline.result.trace, 0), measures_of(run.baseline.metrics));
  run.u_exec_kN.push_back(std::vector<double>(n, 0.0));
  KeepBaselineRecord(problem, &run, nullptr);
  RecordBudget budget{problem.kept_record_bytes};
  JudgeBaselineRecord(&budget, &run);  // the learner has read it

  for (int j = 1; j <= o.trials; ++j) {
    const learner::Signals u = sup.Propose();
    LearningTrial lt;
    lt.trial = j;
    TrialResult r = simulate(u, problem.numerics);
    lt.metrics = MetricsOf(r, problem);
    lt.stats = r.stats;
    for (std::size_t c = 0; c < channels.size(); ++c) lt.channels.push_back(Activity(u[c], channels[c].bounds));
    lt.input_peak_kN = lt.channels[0].peak;
    lt.input_max_step_kN = lt.channels[0].max_step;
    lt.bounds_ok = std::all_of(lt.channels.begin(), lt.channels.end(), [](const auto& a) { return a.bounds_ok; });
    const learner::MultiDecision md = sup.Report(feedback_of(r.trace, j), measures_of(lt.metrics));
    lt.decision = {md.trial, md.gamma_used, md.safe, md.retained, md.failed, md.gamma_next};
    if (check) {
      Numerics tight = problem.numerics.Tightened(problem.check.tighten_factor);
      lt.check = CompareMetrics(lt.metrics, MetricsOf(simulate(u, tight), problem), problem.check);
    }
    for (std::size_t c = 0; c < channels.size(); ++c) run.channels[c].u_exec.push_back(u[c]);
    run.u_exec_kN.push_back(u[0]);
    const std::size_t bytes = RecordBytes(r);
    RecordJudgedTrial(std::move(lt), std::move(r), bytes, &budget, &run);
  }
  ScoreJoint(problem, sup.operators().lowpass, &run);
  return run;
}

}  // namespace gearilc
