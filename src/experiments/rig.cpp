#include "gearilc/experiments/rig.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gearilc/experiments/multichannel.hpp"
#include "gearilc/model/drivetrain.hpp"
#include "gearilc/model/mesh.hpp"

namespace gearilc {

namespace {

// contact is judged where the estimated force exceeds this share of the load: a free flight
// (F = 0) reads a few percent of the load (the second difference at the grid's rate, the load
// at the task's speed rather than the actual one). Against the plant's own contact (mid
// window, measured 2026-12-24 from gearsim.simulate records): nominal 4.55 % against 3.10 %
// (42 re-engagements against 30); 25 um TE and 3000 N s/m 10.19 % against 9.70 % (51 against
// 50); 15 um and 7000 N s/m 0 against 0. The estimate errs on the safe side.
constexpr double kContactShareOfLoad = 0.05;

std::size_t GridSamples(const LearningProblem& p) {
  return static_cast<std::size_t>(std::lround(p.task.horizon_s * p.sampling.rate_Hz)) + 1;
}

void CheckSeries(const std::string& what, const std::vector<double>& v, std::size_t n) {
  if (v.size() != n)
    throw std::invalid_argument(what + " has " + std::to_string(v.size()) + " samples, the grid " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(v[k])) throw std::invalid_argument(what + "[" + std::to_string(k) + "] is not finite");
}

int ControlledMesh(const LearningProblem& p) {
  const auto& d = p.drivetrain;
  return d.controlled_mesh.empty() ? 0 : d.MeshIndex(d.controlled_mesh);
}

}  // namespace

bool RigTrial::AllForcesMeasured() const {
  return std::all_of(force_measured.begin(), force_measured.end(), [](bool b) { return b; });
}

RigSession::RigSession(const LearningProblem& problem)
    : problem_(problem), multi_(problem.MultiChannel()), n_(GridSamples(problem)) {
  RequireValid(problem_);
  RequireValid(CheckOneTask(problem_, "rig"));
  if (problem_.measurement.dte != DteSource::kTrue)
    throw std::invalid_argument("measurement.dte: the rig's record is its measured DTE, and the learner takes it as it is; "
                                "measurement.dte models a simulated sensor (set it to true: the rig's own encoders or "
                                "sensors make the record)");
  const auto& d = problem_.drivetrain;
  if (!d.empty()) plant_ = std::make_shared<const Drivetrain>(DrivetrainOf(problem_), problem_.task);
  // the record's meshes: unnamed for one mesh, by name for several
  if (d.meshes.size() > 1)
    for (const auto& m : d.meshes) mesh_names_.push_back(m.name);
  else
    mesh_names_.push_back("");
  if (!multi_) {
    const auto system = MakeSystem(problem_);
    bias_um_.assign(mesh_names_.size(), 0.0);
    bias_um_[static_cast<std::size_t>(ControlledMesh(problem_))] = system->x_bias_m() * 1e6;
    single_.emplace(learner::UpdateOperators(problem_.learning, n_, problem_.sampling.rate_Hz, system->G_yu_kN_per_um()));
    input_columns_ = {"u_kN"};
    channel_column_ = {0};
  } else {
    // as RunMultiChannelLearning builds its supervisor (MultiChannel() implies a drivetrain)
    const Drivetrain& plant = *plant_;
    for (std::size_t m = 0; m < plant.mesh_count(); ++m) bias_um_.push_back(plant.MeshBias(static_cast<int>(m)) * 1e6);
    const auto channels = ResolveChannels(problem_);
    if (d.actuators.empty()) {
      input_columns_ = {"u_kN"};
    } else {
      for (const auto& a : d.actuators)
        input_columns_.push_back(a.name + (a.kind == DrivetrainActuator::Kind::kTorque ? ".T_N_m" : ".u_kN"));
    }
    std::vector<std::string> mesh_names, channel_names;
    for (std::size_t m = 0; m < plant.mesh_count(); ++m) mesh_names.push_back(plant.MeshName(static_cast<int>(m)));
    std::vector<int> feedback;
    std::vector<learner::ChannelBounds> bounds;
    for (const auto& c : channels) {
      channel_names.push_back(c.actuator);
      feedback.push_back(c.feedback_mesh);
      bounds.push_back(c.bounds);
      channel_column_.push_back(d.actuators.empty() ? 0 : c.input);
    }
    const learner::Matrix H = GainMatrix(plant, channels, problem_.channels.gain_frequency_Hz);
    multi_sup_.emplace(learner::MultiOperators(problem_.learning, bounds, feedback, H, problem_.channels.coordination,
                                               problem_.channels.joint_regularisation, n_, problem_.sampling.rate_Hz),
                       mesh_names, channel_names);
  }
  next_.assign(input_columns_.size(), std::vector<double>(n_, 0.0));
}

std::vector<double> RigSession::EstimatedPairForce(const std::vector<double>& dte_um, const std::vector<double>& u_kN) const {
  const GearParams g = ApplyTerms(problem_.ControlledGear(), problem_.terms);
  const double m_eq = ComputeDerived(g).equivalent_mass_kg, fs = problem_.sampling.rate_Hz;
  std::vector<double> F(n_);
  for (std::size_t k = 0; k < n_; ++k) {
    // the estimate: the relative motion's balance m_eq x'' = F_load + u - F_mesh, with x'' the
    // record's central second difference and F_load the config's at the task's speed
    const std::size_t c = std::clamp<std::size_t>(k, 1, n_ - 2);
    const double a = (dte_um[c + 1] * 1e-6 - 2.0 * (dte_um[c] * 1e-6) + dte_um[c - 1] * 1e-6) * fs * fs;
    const double load = mesh::Load(g, problem_.task.SpeedAt(static_cast<double>(k) / fs));
    const double f = load + u_kN[k] * 1e3 - m_eq * a;
    F[k] = f > kContactShareOfLoad * std::fabs(load) ? f : 0.0;
  }
  return F;
}

void RigSession::EstimatedMeshForce(int m, const std::vector<double>& dte_um, std::vector<double>* F_N,
                                    std::vector<int>* I_c) const {
  // the mesh's contact law at the recorded DTE, its rate the record's central difference, the
  // stiffness and TE at the task's mesh phase (the drivetrain's meshes run on the task's angle)
  const MeshModel& model = plant_->mesh(m);
  const double fs = problem_.sampling.rate_Hz, ratio = plant_->MeshPhaseRatio(m), offset = plant_->MeshPhaseOffset(m);
  F_N->resize(n_);
  I_c->resize(n_);
  for (std::size_t k = 0; k < n_; ++k) {
    const double t = static_cast<double>(k) / fs;
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, n_ - 1);
    MeshState s{dte_um[k] * 1e-6, (dte_um[b] - dte_um[a]) * 1e-6 * fs / static_cast<double>(b - a),
                ratio * problem_.task.AngleAt(t) + offset, ratio * problem_.task.SpeedAt(t)};
    Observation o{};
    model.Observe(s, model.Classify(s), &o);
    (*F_N)[k] = o.F_mesh_N;
    (*I_c)[k] = o.I_c;  // either flank
  }
}

TrialMetrics RigSession::MetricsOf(const RigRecord& rec, const std::vector<RigMeasures>& measures,
                                   const learner::Signals& u) const {
  const double fs = problem_.sampling.rate_Hz;
  const Windows w = problem_.windows.Effective(problem_.task);
  // a record of one mesh: its trace, the contact where the force (measured, or the pair's
  // estimate) is positive, or where the drivetrain mesh's contact law puts it
  auto mesh_trial = [&](std::size_t m) {
    TrialResult r;
    Trace& t = r.trace;
    t.t_s.resize(n_);
    t.x_rel_m.resize(n_);
    t.F_mesh_N.resize(n_);
    t.I_c.resize(n_);
    const RigMeshRecord& mr = rec.meshes[m];
    for (std::size_t k = 0; k < n_; ++k) {
      t.t_s[k] = static_cast<double>(k) / fs;
      t.x_rel_m[k] = mr.dte_um[k] * 1e-6;
    }
    if (!mr.force_kN.empty() || problem_.drivetrain.empty()) {
      if (!mr.force_kN.empty())
        for (std::size_t k = 0; k < n_; ++k) t.F_mesh_N[k] = mr.force_kN[k] * 1e3;
      else
        t.F_mesh_N = EstimatedPairForce(mr.dte_um, u[0]);
      for (std::size_t k = 0; k < n_; ++k) t.I_c[k] = t.F_mesh_N[k] > 0.0 ? 1 : 0;
    } else {
      EstimatedMeshForce(static_cast<int>(m), mr.dte_um, &t.F_mesh_N, &t.I_c);
    }
    return r;
  };
  auto with_measures = [&](TrialMetrics tm, std::size_t m) {
    if (!measures.empty()) {
      tm.contact_loss_pct = measures[m].contact_loss_pct;
      tm.reengagements = measures[m].reengagements;
      tm.mesh_force_peak_kN = measures[m].mesh_force_peak_kN;
    }
    return tm;
  };
  if (problem_.drivetrain.empty()) return with_measures(ComputeMetrics(mesh_trial(0), w, problem_.sampling, 0), 0);
  // a drivetrain: every mesh's metrics, the learning mesh's as the flat figures (as MetricsOf)
  const std::size_t controlled = static_cast<std::size_t>(ControlledMesh(problem_));
  TrialMetrics flat;
  std::vector<MeshMetrics> meshes;
  for (std::size_t m = 0; m < rec.meshes.size(); ++m) {
    const TrialMetrics mm = with_measures(ComputeMetrics(mesh_trial(m), w, problem_.sampling, 0), m);
    if (m == controlled) flat = mm;
    meshes.push_back({problem_.drivetrain.meshes[m].name, mm});
  }
  flat.meshes = std::move(meshes);
  return flat;
}

void RigSession::CheckRecord(const RigRecord& rec, const std::vector<RigMeasures>& measures) const {
  const std::size_t M = mesh_names_.size();
  if (rec.meshes.size() != M)
    throw std::invalid_argument("the record has " + std::to_string(rec.meshes.size()) + " meshes, the config " +
                                std::to_string(M));
  if (!measures.empty() && measures.size() != M)
    throw std::invalid_argument("the measures are given for " + std::to_string(measures.size()) + " meshes, the config has " +
                                std::to_string(M));
  for (std::size_t m = 0; m < M; ++m) {
    const std::string pre = mesh_names_[m].empty() ? "" : mesh_names_[m] + ".";
    CheckSeries(pre + "dte_um", rec.meshes[m].dte_um, n_);
    if (!rec.meshes[m].force_kN.empty()) CheckSeries(pre + "mesh_force_kN", rec.meshes[m].force_kN, n_);
  }
}

const RigTrial& RigSession::Report(const RigRecord& rec, const std::vector<RigMeasures>& measures) {
  CheckRecord(rec, measures);
  RigTrial t;
  t.trial = next_trial();
  t.metrics = MetricsOf(rec, measures, next_);
  for (const auto& m : rec.meshes) t.force_measured.push_back(!m.force_kN.empty());
  t.measures_given = !measures.empty();
  t.u_exec = next_;
  // the learner's feedback, as gearsim run forms it from the true DTE: y = dte_um - bias_um
  auto feedback = [&](std::size_t m) {
    std::vector<double> y(n_);
    for (std::size_t k = 0; k < n_; ++k) y[k] = rec.meshes[m].dte_um[k] - bias_um_[m];
    return y;
  };
  if (!multi_) {
    const learner::TrialMeasures tm = MeasuresOf(t.metrics);
    auto y = feedback(static_cast<std::size_t>(ControlledMesh(problem_)));
    if (t.trial == 0) single_->Start(std::move(y), tm);
    else t.decision = single_->Report(std::move(y), tm);
    trials_.push_back(std::move(t));
    next_[0] = single_->Propose();
    return trials_.back();
  }
  learner::Signals y;
  std::vector<learner::TrialMeasures> tm;
  for (std::size_t m = 0; m < rec.meshes.size(); ++m) {
    y.push_back(feedback(m));
    tm.push_back(MeasuresOf(t.metrics.meshes[m].metrics));
  }
  if (t.trial == 0) {
    multi_sup_->Start(std::move(y), tm);
  } else {
    const learner::MultiDecision md = multi_sup_->Report(std::move(y), tm);
    t.decision = {md.trial, md.gamma_used, md.safe, md.retained, md.failed, md.gamma_next};
  }
  trials_.push_back(std::move(t));
  const learner::Signals& u = multi_sup_->Propose();
  for (auto& col : next_) std::fill(col.begin(), col.end(), 0.0);
  for (std::size_t c = 0; c < u.size(); ++c) next_[static_cast<std::size_t>(channel_column_[c])] = u[c];
  return trials_.back();
}

std::vector<learner::Scores> RigSession::Scores() const {
  std::vector<learner::Scores> s;
  if (trials_.empty()) return s;
  const auto& o = problem_.learning;
  if (multi_) {
    std::vector<const TrialMetrics*> metrics;
    std::vector<std::vector<const std::vector<double>*>> inputs;
    std::vector<int> ids;
    std::vector<bool> retained;
    for (std::size_t j = 1; j < trials_.size(); ++j) {
      metrics.push_back(&trials_[j].metrics);
      inputs.emplace_back();
      for (int col : channel_column_) inputs.back().push_back(&trials_[j].u_exec[static_cast<std::size_t>(col)]);
      ids.push_back(static_cast<int>(j));
      retained.push_back(trials_[j].decision.retained);
    }
    return ScoreJointly(problem_, multi_sup_->operators().lowpass, trials_[0].metrics, metrics, ids, inputs, retained).joint;
  }
  const auto perf0 = PerformanceOf(trials_[0].metrics);
  const auto steady = SamplesBetween(problem_.windows.Effective(problem_.task).steady_start_s, problem_.task.horizon_s,
                                     problem_.sampling, static_cast<long>(n_));
  std::vector<learner::Scores*> basis, all;
  for (std::size_t j = 1; j < trials_.size(); ++j) {
    s.push_back(learner::Score(perf0, PerformanceOf(trials_[j].metrics), o.epsilon));
    learner::InputQuality(trials_[j].u_exec[0], single_->operators().lowpass, static_cast<std::size_t>(steady.begin),
                          problem_.sampling.rate_Hz, &s.back());
  }
  for (std::size_t j = 1; j < trials_.size(); ++j) {
    all.push_back(&s[j - 1]);
    if (trials_[j].decision.retained) basis.push_back(&s[j - 1]);
  }
  learner::NormaliseCost(basis, all);
  return s;
}

learner::Selection RigSession::Select(const std::vector<learner::Scores>& s) const {
  std::vector<int> ids;
  std::vector<learner::Scores> cand;
  for (std::size_t j = 1; j < trials_.size(); ++j)
    if (trials_[j].decision.retained) {
      ids.push_back(static_cast<int>(j));
      cand.push_back(s[j - 1]);
    }
  return learner::Select(ids, cand, problem_.learning.selection_rms_fraction);
}

}  // namespace gearilc
