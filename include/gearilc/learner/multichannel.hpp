#pragma once
// Multi-channel CF-ILC (docs/model.md, "Several channels"): C input channels, each an
// actuator with its own unit and bounds, learning from M measured meshes, each a DTE record
// with its own acceptance measures. Eq. 19 per channel with the scalar G_yu replaced by a
// gain matrix G (C x M) from every mesh's DTE to every channel's input:
//   u~_c = q_f u_c - gamma_j w . sum_m G[c][m] y_m
// and Eq. 20 per channel (Q_lp, w, D_P), then the projections onto every channel's bounds.
// G is made from the static gain matrix H (M x C: um of each mesh's DTE per unit of each
// channel's input) by the coordination:
//   parallel: G[c][f(c)] = 1 / H[f(c)][c] on the channel's own feedback mesh f(c), 0 on the
//     others: each channel is the single-channel law on its mesh (for a line-of-action channel
//     on its own mesh of a serial train 1 / H is the mesh's k_m, the paper's G_yu); the
//     projections are the channels' own Pi_U and Pi_V;
//   joint: G = (H' H + lambda I)^-1 H', the regularised least-squares inverse, lambda =
//     regularisation x trace(H' H) / C; the projection is joint: at each sample, in order,
//     the input nearest the requested one in the metric Q = H' H + lambda I (the DTE it
//     moves) inside every channel's amplitude box and increment bound from its previous
//     sample. With a diagonal Q it is Pi_V Pi_U channel by channel.
// Acceptance is one verdict per trial over every mesh: a trial is retained only when no mesh
// exceeds its limits against the last accepted trial and every channel's executed input is
// inside its bounds. Like the single-channel supervisor it never sees the plant; it includes
// nothing of gearilc outside learner/.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gearilc/learner/dc_removal.hpp"
#include "gearilc/learner/lowpass.hpp"
#include "gearilc/learner/options.hpp"
#include "gearilc/learner/projection.hpp"
#include "gearilc/learner/supervisor.hpp"
#include "gearilc/learner/window.hpp"

namespace gearilc::learner {

// one channel's input bounds, in its own unit (kN for a line-of-action force, N m for a torque)
struct ChannelBounds {
  double u_min = -0.70, u_max = 0.70, du_max = 0.20;
};

enum class Coordination { kParallel, kJoint };

using Signals = std::vector<std::vector<double>>;  // [channel or mesh][sample]
using Matrix = std::vector<std::vector<double>>;   // row-major

// the joint projection's metric Q = H' H + lambda I (C x C)
inline Matrix JointMetric(const Matrix& H, std::size_t C, double regularisation) {
  Matrix Q(C, std::vector<double>(C, 0.0));
  double trace = 0.0;
  for (std::size_t a = 0; a < C; ++a)
    for (std::size_t b = 0; b < C; ++b) {
      for (const auto& row : H) Q[a][b] += row[a] * row[b];
      if (a == b) trace += Q[a][a];
    }
  const double lambda = regularisation * trace / static_cast<double>(std::max<std::size_t>(C, 1));
  for (std::size_t a = 0; a < C; ++a) Q[a][a] += lambda;
  return Q;
}

// G of the coordination from H (M x C) and each channel's feedback mesh; throws
// std::invalid_argument when a parallel channel's own gain is zero or H is not M x C
inline Matrix ChannelGains(const Matrix& H, const std::vector<int>& feedback_mesh, Coordination coordination,
                           double regularisation) {
  const std::size_t M = H.size(), C = feedback_mesh.size();
  for (const auto& row : H)
    if (row.size() != C) throw std::invalid_argument("ChannelGains: H must have one column per channel");
  Matrix G(C, std::vector<double>(M, 0.0));
  if (coordination == Coordination::kParallel) {
    for (std::size_t c = 0; c < C; ++c) {
      const int m = feedback_mesh[c];
      if (m < 0 || static_cast<std::size_t>(m) >= M) throw std::invalid_argument("ChannelGains: feedback mesh out of range");
      const double h = H[static_cast<std::size_t>(m)][c];
      if (!(std::fabs(h) > 0.0) || !std::isfinite(h))
        throw std::invalid_argument("ChannelGains: channel " + std::to_string(c) + " does not move its own mesh (H = 0)");
      G[c][static_cast<std::size_t>(m)] = 1.0 / h;
    }
    return G;
  }
  // G = Q^-1 H' by Gauss-Jordan with partial pivoting (Q is C x C, C <= 8)
  Matrix A = JointMetric(H, C, regularisation), X(C, std::vector<double>(M, 0.0));
  for (std::size_t a = 0; a < C; ++a)
    for (std::size_t m = 0; m < M; ++m) X[a][m] = H[m][a];
  for (std::size_t col = 0; col < C; ++col) {
    std::size_t piv = col;
    for (std::size_t r = col + 1; r < C; ++r)
      if (std::fabs(A[r][col]) > std::fabs(A[piv][col])) piv = r;
    if (!(std::fabs(A[piv][col]) > 0.0)) throw std::invalid_argument("ChannelGains: H' H + lambda I is singular");
    std::swap(A[piv], A[col]);
    std::swap(X[piv], X[col]);
    for (std::size_t r = 0; r < C; ++r) {
      if (r == col) continue;
      const double f = A[r][col] / A[col][col];
      for (std::size_t k = col; k < C; ++k) A[r][k] -= f * A[col][k];
      for (std::size_t m = 0; m < M; ++m) X[r][m] -= f * X[col][m];
    }
  }
  for (std::size_t a = 0; a < C; ++a)
    for (std::size_t m = 0; m < M; ++m) G[a][m] = X[a][m] / A[a][a];
  return G;
}

// min (v - t)' Q (v - t) over the box lo <= v <= hi: cyclic coordinate descent, exact on each
// coordinate, until no coordinate moves by more than 1e-15 of its box (Q symmetric positive
// definite: it converges to the unique minimiser). v starts at the box-clamped target.
inline std::vector<double> BoxProjection(const Matrix& Q, const std::vector<double>& t, const std::vector<double>& lo,
                                         const std::vector<double>& hi) {
  const std::size_t C = t.size();
  std::vector<double> v(C);
  for (std::size_t c = 0; c < C; ++c) v[c] = std::clamp(t[c], lo[c], hi[c]);
  for (int sweep = 0; sweep < 1000; ++sweep) {
    double moved = 0.0;
    for (std::size_t c = 0; c < C; ++c) {
      // d/dv_c: 2 sum_b Q[c][b] (v_b - t_b) = 0 for v_c, the others fixed
      double r = 0.0;
      for (std::size_t b = 0; b < C; ++b)
        if (b != c) r += Q[c][b] * (v[b] - t[b]);
      const double next = std::clamp(t[c] - r / Q[c][c], lo[c], hi[c]);
      moved = std::max(moved, std::fabs(next - v[c]) / std::max(hi[c] - lo[c], 1e-300));
      v[c] = next;
    }
    if (moved <= 1e-15) break;
  }
  return v;
}

// the operators of a multi-channel learner: the shared window and filter, the channels'
// bounds, the gains and, for joint coordination, the projection's metric
struct MultiOperators {
  MultiOperators(const Options& o, std::vector<ChannelBounds> bounds, std::vector<int> feedback_mesh, Matrix H,
                 Coordination coordination, double regularisation, std::size_t n, double fs)
      : options(o), window(MakeWindow(n, fs, o.window_start_s, o.window_end_s, o.window_ramp_s)),
        lowpass(n, fs, o.cutoff_Hz), bounds(std::move(bounds)), feedback(std::move(feedback_mesh)),
        H(std::move(H)), coordination(coordination) {
    if (n == 0) throw std::invalid_argument("MultiOperators: n must be >= 1 (samples per trial)");
    if (!(std::isfinite(fs) && fs > 0.0)) throw std::invalid_argument("MultiOperators: fs must be positive and finite");
    if (this->bounds.empty() || this->bounds.size() != feedback.size())
      throw std::invalid_argument("MultiOperators: one feedback mesh per channel, at least one channel");
    for (std::size_t c = 0; c < this->bounds.size(); ++c) {
      const ChannelBounds& b = this->bounds[c];
      if (!(b.u_min <= 0.0 && b.u_max >= 0.0 && b.u_max > b.u_min && b.du_max > 0.0))
        throw std::invalid_argument("MultiOperators: channel " + std::to_string(c) +
                                    "'s box must contain 0 and its increment bound be positive");
    }
    for (const auto& row : this->H)
      for (double h : row)
        if (!std::isfinite(h)) throw std::invalid_argument("MultiOperators: H must be finite");
    G = ChannelGains(this->H, feedback, coordination, regularisation);
    if (coordination == Coordination::kJoint) Q = JointMetric(this->H, this->bounds.size(), regularisation);
  }
  std::size_t channels() const { return bounds.size(); }
  std::size_t meshes() const { return H.size(); }

  Options options;
  Window window;
  LowPass lowpass;
  std::vector<ChannelBounds> bounds;
  std::vector<int> feedback;  // each channel's own mesh
  Matrix H, G, Q;             // H: M x C (um per unit); G: C x M (unit per um); Q: C x C (joint)
  Coordination coordination;
};

// every channel's bounds, sample by sample: separately (parallel: Pi_V Pi_U) or jointly
inline Signals ProjectChannels(const MultiOperators& op, Signals u) {
  const std::size_t C = op.channels();
  if (op.coordination == Coordination::kParallel) {
    for (std::size_t c = 0; c < C; ++c)
      u[c] = ProjectIncrement(ProjectAmplitude(std::move(u[c]), op.bounds[c].u_min, op.bounds[c].u_max),
                              op.bounds[c].du_max);
    return u;
  }
  const std::size_t n = u[0].size();
  std::vector<double> t(C), lo(C), hi(C);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t c = 0; c < C; ++c) {
      const ChannelBounds& b = op.bounds[c];
      t[c] = u[c][k];
      lo[c] = k == 0 ? b.u_min : std::max(b.u_min, u[c][k - 1] - b.du_max);
      hi[c] = k == 0 ? b.u_max : std::min(b.u_max, u[c][k - 1] + b.du_max);
    }
    const std::vector<double> v = BoxProjection(op.Q, t, lo, hi);
    for (std::size_t c = 0; c < C; ++c) u[c][k] = v[c];
  }
  return u;
}

// Eq. 19 per channel: u~_c = q_f u_c - sum_m gamma w G[c][m] y_m (one term: the
// single-channel expression, to the bit)
inline Signals RawCandidates(const MultiOperators& op, const Signals& u, const Signals& y, double gamma) {
  Signals r(u.size());
  for (std::size_t c = 0; c < u.size(); ++c) {
    r[c].resize(u[c].size());
    for (std::size_t k = 0; k < r[c].size(); ++k) {
      double v = op.options.q_f * u[c][k];
      for (std::size_t m = 0; m < y.size(); ++m)
        if (op.G[c][m] != 0.0) v -= gamma * op.window.w[k] * op.G[c][m] * y[m][k];
      r[c][k] = v;
    }
  }
  return r;
}

// Eq. 20 per channel, then the projections: u_cand = Pi (D_P (w . Q_lp(u~)))
inline Signals StoredCandidates(const MultiOperators& op, Signals raw) {
  for (auto& u : raw) {
    u = op.lowpass.Apply(u);
    for (std::size_t k = 0; k < u.size(); ++k) u[k] *= op.window.w[k];
    u = RemovePlateauMean(std::move(u), op.window.plateau);
  }
  return ProjectChannels(op, std::move(raw));
}

// Algorithm 1, lines 3-4, per channel: u_exec = Pi (w . u_cand)
inline Signals ExecutedInputs(const MultiOperators& op, Signals cand) {
  for (auto& u : cand)
    for (std::size_t k = 0; k < u.size(); ++k) u[k] *= op.window.w[k];
  return ProjectChannels(op, std::move(cand));
}

// the verdict on one executed multi-channel trial; failed names "<mesh>.<limit>" and
// "<channel>.input_amplitude" / "<channel>.input_increment"
struct MultiDecision {
  int trial = 0;
  double gamma_used = 0.0;
  bool safe = true;
  bool retained = true;
  std::vector<std::string> failed;
  std::vector<int> meshes_failed;  // the meshes that exceeded a limit
  double gamma_next = 0.0;
};

// the trial supervisor of Algorithm 1 over several channels and meshes; the calls go Start,
// then Propose and Report in turn, as the single-channel supervisor's
class MultiSupervisor {
 public:
  // names: the meshes' and the channels' names for the verdicts (default mesh0.., channel0..)
  explicit MultiSupervisor(MultiOperators ops, std::vector<std::string> mesh_names = {},
                           std::vector<std::string> channel_names = {})
      : op_(std::move(ops)), gamma_(op_.options.gamma0), mesh_names_(std::move(mesh_names)),
        channel_names_(std::move(channel_names)) {
    for (std::size_t m = mesh_names_.size(); m < op_.meshes(); ++m) mesh_names_.push_back("mesh" + std::to_string(m));
    for (std::size_t c = channel_names_.size(); c < op_.channels(); ++c)
      channel_names_.push_back("channel" + std::to_string(c));
  }

  // the baseline trial 0: u_0 = 0 on every channel, each mesh's feedback and measures
  void Start(Signals y_um, const std::vector<TrialMeasures>& m0) {
    Check("Start", y_um, m0);
    y_ = std::move(y_um);
    u_.assign(op_.channels(), std::vector<double>(size(), 0.0));
    last_ = m0;
    last_safe_ = m0;
    next_trial_ = 1;
    gamma_ = op_.options.gamma0;
    started_ = true;
    pending_ = false;
  }

  // every channel's stored candidate (kept pending) and the inputs to execute
  const Signals& Propose() {
    if (!started_) throw std::logic_error("MultiSupervisor::Propose: called before Start");
    cand_ = StoredCandidates(op_, RawCandidates(op_, u_, y_, gamma_));
    exec_ = ExecutedInputs(op_, cand_);
    pending_ = true;
    return exec_;
  }

  // one verdict over every mesh and channel; retain or roll back; update the gain
  MultiDecision Report(Signals y_um, const std::vector<TrialMeasures>& m) {
    if (!started_) throw std::logic_error("MultiSupervisor::Report: called before Start");
    if (!pending_) throw std::logic_error("MultiSupervisor::Report: called before Propose");
    Check("Report", y_um, m);
    pending_ = false;
    const auto& o = op_.options;
    MultiDecision d;
    d.trial = next_trial_++;
    d.gamma_used = gamma_;
    // the reference: the last accepted trial (the no-rollback comparator: the last safe one,
    // as the single-channel supervisor's option says)
    const auto& refs = !o.rollback && o.norollback_judge_last_safe ? last_safe_ : last_;
    for (std::size_t i = 0; i < op_.meshes(); ++i) {
      const TrialMeasures& ref = refs[i];
      const std::string& name = mesh_names_[i];
      const auto exceeded = ExceededLimits(m[i], ref, o);
      for (const auto& f : exceeded) d.failed.push_back(name + "." + f);
      if (!exceeded.empty()) d.meshes_failed.push_back(static_cast<int>(i));
    }
    for (std::size_t c = 0; c < op_.channels(); ++c) {
      const ChannelBounds& b = op_.bounds[c];
      for (const auto& f : BrokenBounds(exec_[c], b.u_min, b.u_max, b.du_max)) d.failed.push_back(channel_names_[c] + "." + f);
    }
    d.safe = d.failed.empty();
    d.retained = d.safe || !o.rollback;
    if (d.safe) last_safe_ = m;
    if (d.retained) {
      u_ = cand_;
      y_ = std::move(y_um);
      last_ = m;
    }
    const bool reward = d.safe || (!o.rollback && !o.norollback_judge_last_safe);
    gamma_ = NextGain(gamma_, reward, o);
    d.gamma_next = gamma_;
    return d;
  }

  double gamma() const { return gamma_; }
  int next_trial() const { return next_trial_; }
  const Signals& retained_inputs() const { return u_; }
  const Signals& executed_inputs() const { return exec_; }
  const MultiOperators& operators() const { return op_; }
  std::size_t size() const { return op_.window.w.size(); }

 private:
  void Check(const char* call, const Signals& y, const std::vector<TrialMeasures>& m) const {
    const std::string at = std::string("MultiSupervisor::") + call + ": ";
    if (y.size() != op_.meshes() || m.size() != op_.meshes())
      throw std::invalid_argument(at + "one feedback record and one set of measures per mesh (" +
                                  std::to_string(op_.meshes()) + ")");
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (y[i].size() != size())
        throw std::invalid_argument(at + mesh_names_[i] + ": y_um has " + std::to_string(y[i].size()) +
                                    " samples, expected " + std::to_string(size()));
      for (double v : y[i])
        if (!std::isfinite(v)) throw std::invalid_argument(at + mesh_names_[i] + ": y_um is not finite");
      if (!(std::isfinite(m[i].contact_loss_pct) && m[i].contact_loss_pct >= 0.0 && m[i].reengagements >= 0 &&
            std::isfinite(m[i].peak_force_kN) && m[i].peak_force_kN >= 0.0))
        throw std::invalid_argument(at + mesh_names_[i] + ": the measures must be finite and >= 0");
    }
  }

  MultiOperators op_;
  Signals u_, y_, cand_, exec_;
  std::vector<TrialMeasures> last_, last_safe_;
  double gamma_;
  int next_trial_ = 1;
  bool started_ = false, pending_ = false;
  std::vector<std::string> mesh_names_, channel_names_;
};

}  // namespace gearilc::learner
