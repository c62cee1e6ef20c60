#pragma once
// The trial supervisor of Algorithm 1: proposes the next executed input from the last
// accepted (u, y), then judges the executed trial against the acceptance limits and either
// retains the candidate (gain up) or rolls back to the last accepted state (gain down).
// It never sees the plant: it takes the trial's DTE feedback y (um) and its measures, so it
// can drive any simulator or a test rig.
// The calls go Start, then Propose and Report in turn. A call out of that order throws
// std::logic_error; a feedback of the wrong length (not the operators' n), a non-finite
// sample or a non-finite or negative measure throws std::invalid_argument, naming it. Either
// way the supervisor is left as it was.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gearilc/learner/update.hpp"

namespace gearilc::learner {

// what the acceptance rule looks at, from one executed trial
struct TrialMeasures {
  double contact_loss_pct = 0.0;  // mid window
  long reengagements = 0;         // mid window
  double peak_force_kN = 0.0;     // window peak |F_mesh|
};

// the verdict on one executed trial
struct Decision {
  int trial = 0;            // j + 1
  double gamma_used = 0.0;  // gamma_j that made the candidate
  bool safe = true;         // every limit held
  bool retained = true;     // the candidate became the learning state (CF-ILC: == safe)
  std::vector<std::string> failed;  // limits that failed: contact_loss, reengagements, peak_force,
                                    // input_amplitude, input_increment
  double gamma_next = 0.0;
};

// the acceptance limits a trial's measures m exceed against the reference trial's (Algorithm 1,
// line 5): contact_loss, reengagements, peak_force
inline std::vector<std::string> ExceededLimits(const TrialMeasures& m, const TrialMeasures& ref, const Options& o) {
  std::vector<std::string> failed;
  if (m.contact_loss_pct > ref.contact_loss_pct + o.accept_loss_pp) failed.push_back("contact_loss");
  if (m.reengagements > ref.reengagements + o.accept_reengagements) failed.push_back("reengagements");
  if (m.peak_force_kN > o.accept_peak_ratio * ref.peak_force_kN) failed.push_back("peak_force");
  return failed;
}

// the bounds an executed input leaves (to 1e-12): input_amplitude, input_increment
inline std::vector<std::string> BrokenBounds(const std::vector<double>& u, double u_min, double u_max, double du_max) {
  std::vector<std::string> failed;
  const double tol = 1e-12;
  for (double v : u)
    if (v < u_min - tol || v > u_max + tol) {
      failed.push_back("input_amplitude");
      break;
    }
  if (MaxIncrement(u) > du_max + tol) failed.push_back("input_increment");
  return failed;
}

// the gain after a verdict: up to its cap after a rewarded trial, down after the others
inline double NextGain(double gamma, bool reward, const Options& o) {
  if (reward) return std::min(gamma * o.gamma_up, o.gamma_max);
  return gamma * o.gamma_down;  // rollback: the learning state stays at the last accepted (u, y)
}

class Supervisor {
 public:
  explicit Supervisor(UpdateOperators ops) : op_(std::move(ops)), gamma_(op_.options.gamma0) {}

  // the baseline trial 0: u_0 = 0 with its feedback and measures (again: a new run)
  void Start(std::vector<double> y_um, const TrialMeasures& m0) {
    CheckFeedback("Start", y_um);
    CheckMeasures("Start", m0);
    y_ = std::move(y_um);
    u_.assign(y_.size(), 0.0);
    last_ = m0;
    last_safe_ = m0;
    next_trial_ = 1;
    gamma_ = op_.options.gamma0;
    started_ = true;
    pending_ = false;
  }

  // lines 1-4: the stored candidate (kept pending) and the input to execute
  const std::vector<double>& Propose() {
    if (!started_) throw std::logic_error("Supervisor::Propose: called before Start");
    cand_ = StoredCandidate(op_, RawCandidate(op_, u_, y_, gamma_));
    exec_ = ExecutedInput(op_, cand_);
    pending_ = true;
    return exec_;
  }

  // lines 5-10: judge the executed trial; retain or roll back; update the gain
  Decision Report(std::vector<double> y_um, const TrialMeasures& m) {
    if (!started_) throw std::logic_error("Supervisor::Report: called before Start");
    if (!pending_)
      throw std::logic_error("Supervisor::Report: called before Propose (each Report judges the input of one Propose)");
    CheckFeedback("Report", y_um);
    CheckMeasures("Report", m);
    pending_ = false;
    const auto& o = op_.options;
    Decision d;
    d.trial = next_trial_++;
    d.gamma_used = gamma_;
    // the reference: the last accepted trial; for the no-rollback comparator the last safe
    // one (or, as an option, the last kept one, safe or not)
    const TrialMeasures& ref = !o.rollback && o.norollback_judge_last_safe ? last_safe_ : last_;
    d.failed = ExceededLimits(m, ref, o);
    for (auto& f : BrokenBounds(exec_, o.u_min_kN, o.u_max_kN, o.du_max_kN)) d.failed.push_back(std::move(f));
    d.safe = d.failed.empty();
    d.retained = d.safe || !o.rollback;
    if (d.safe) last_safe_ = m;
    if (d.retained) {
      u_ = cand_;
      y_ = std::move(y_um);
      last_ = m;
    }
    // the gain follows the verdict: up after a safe trial, down after an unsafe one (the
    // no-rollback comparator keeps the state but not the gain's reward, unless judged
    // against the last kept trial as before 0.2)
    const bool reward = d.safe || (!o.rollback && !o.norollback_judge_last_safe);
    gamma_ = NextGain(gamma_, reward, o);
    d.gamma_next = gamma_;
    return d;
  }

  double gamma() const { return gamma_; }
  int next_trial() const { return next_trial_; }
  const std::vector<double>& retained_input() const { return u_; }
  const std::vector<double>& executed_input() const { return exec_; }
  const UpdateOperators& operators() const { return op_; }
  std::size_t size() const { return op_.window.w.size(); }  // n: samples of y and u

 private:
  // a non-finite value as the messages name it
  static std::string NonFinite(double v) { return std::isnan(v) ? "NaN" : v > 0 ? "inf" : "-inf"; }

  void CheckFeedback(const char* call, const std::vector<double>& y) const {
    const std::string at = std::string("Supervisor::") + call + ": ";
    if (y.size() != size())
      throw std::invalid_argument(at + "y_um has " + std::to_string(y.size()) + " samples, expected " +
                                  std::to_string(size()));
    for (std::size_t k = 0; k < y.size(); ++k)
      if (!std::isfinite(y[k])) throw std::invalid_argument(at + "y_um[" + std::to_string(k) + "] is " + NonFinite(y[k]));
  }

  static void CheckMeasures(const char* call, const TrialMeasures& m) {
    const std::string at = std::string("Supervisor::") + call + ": measures.";
    auto amount = [&](const char* name, double v) {
      if (!std::isfinite(v)) throw std::invalid_argument(at + name + " is " + NonFinite(v));
      if (v < 0.0) {
        std::ostringstream os;
        os << at << name << " is " << v << ", must be >= 0";
        throw std::invalid_argument(os.str());
      }
    };
    amount("contact_loss_pct", m.contact_loss_pct);
    if (m.reengagements < 0)
      throw std::invalid_argument(at + "reengagements is " + std::to_string(m.reengagements) + ", must be >= 0");
    amount("peak_force_kN", m.peak_force_kN);
  }

  UpdateOperators op_;
  std::vector<double> u_, y_, cand_, exec_;
  TrialMeasures last_, last_safe_;
  double gamma_;
  int next_trial_ = 1;
  bool started_ = false;  // Start has been called
  bool pending_ = false;  // a proposal awaits its Report
};

}  // namespace gearilc::learner
