// The segment driver: one fixed contact mode per integration segment, every switch located
// as a root of a named witness (by the stepper, or here by bisection), the mode changed
// there and the stepper restarted. Samples of the grid come from the stepper's dense output.

#include "gearilc/integrate/segment_driver.hpp"
#include "gearilc/integrate/stepped_trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace gearilc {

std::vector<Segment> BuildSegments(const HybridSystem& plant, const Sampling& sampling, const std::vector<double>& u_kN,
                                   bool every_sample, const std::vector<std::vector<double>>& more) {
  const double fs = sampling.rate_Hz;
  const Task& task = plant.task();
  const long n_last = std::lround(task.horizon_s * fs);
  // a stop: its time, its grid sample (or -1)
  struct Stop {
    double t;
    long k;
  };
  std::vector<Stop> stops;
  auto grid = [&](long k) { stops.push_back({static_cast<double>(k) / fs, k}); };
  auto at = [&](double t) {
    if (!(t > 0.0 && t < task.horizon_s)) return;
    const double kd = t * fs;
    if (std::fabs(kd - std::round(kd)) <= 1e-9 * std::max(1.0, kd)) grid(std::lround(kd));
    else stops.push_back({t, -1});
  };
  grid(n_last);
  const auto& pieces = plant.task_segments();
  for (std::size_t i = 1; i < pieces.size(); ++i) at(pieces[i].t_begin_s);
  for (const auto& d : plant.disturbance().Stops(task.horizon_s)) at(d.t_s);
  if (every_sample) {
    for (long k = 1; k < n_last; ++k) grid(k);
  } else {
    auto changes = [&](const std::vector<double>& u, long k) {
      return !u.empty() && u[static_cast<std::size_t>(k)] != u[static_cast<std::size_t>(k - 1)];
    };
    for (long k = 1; k < n_last; ++k) {
      bool change = changes(u_kN, k);
      for (const auto& u : more) change = change || changes(u, k);
      if (change) grid(k);
    }
  }
  std::sort(stops.begin(), stops.end(), [](const Stop& a, const Stop& b) { return a.t < b.t; });
  stops.erase(std::unique(stops.begin(), stops.end(), [](const Stop& a, const Stop& b) { return a.t == b.t; }),
              stops.end());
  std::vector<Segment> segs;
  Stop from{0.0, 0};
  for (const Stop& to : stops) {
    if (!(to.t > from.t) || to.k > n_last) continue;
    // the piece, the held input and the stepwise disturbance in force inside the segment
    const double t_mid = 0.5 * (from.t + to.t);
    const long k_held = from.k >= 0 ? from.k : static_cast<long>(std::floor(from.t * fs));
    const double F = u_kN.empty() ? 0.0 : 1000.0 * u_kN[static_cast<std::size_t>(k_held)];
    const long k_inside = to.k >= 0 ? to.k - 1 : static_cast<long>(std::floor(to.t * fs));
    segs.push_back({from.t, to.t, from.k, to.k, k_inside, static_cast<int>(Task::SegmentAt(pieces, t_mid)), F,
                    plant.disturbance().Piecewise(t_mid)});
    for (std::size_t i = 0; i < more.size() && i < segs.back().more.size(); ++i)
      segs.back().more[i] = more[i].empty() ? 0.0 : 1000.0 * more[i][static_cast<std::size_t>(k_held)];
    from = to;
  }
  return segs;
}

std::vector<char> Crossed(std::span<const double> g0, std::span<const double> g1, std::span<const Direction> dir) {
  std::vector<char> c(dir.size(), 0);
  for (std::size_t i = 0; i < dir.size(); ++i) {
    if (dir[i] == Direction::kRising) c[i] = g0[i] < 0.0 && g1[i] >= 0.0;
    else if (dir[i] == Direction::kFalling) c[i] = g0[i] > 0.0 && g1[i] <= 0.0;
  }
  return c;
}

namespace {

bool Any(const std::vector<char>& c) {
  for (char b : c)
    if (b) return true;
  return false;
}

// the equations of a segment in plant coordinates, or in split coordinates z = x - x_c,
// theta_z = theta - theta_c, omega_z = omega - omega_c for a held input (input_response.hpp)
class SegmentSystem : public OdeSystem {
 public:
  SegmentSystem(const HybridSystem& plant, const InputResponse* split)
      : plant_(plant), split_(split), n_(plant.size()), shifted_(plant.size()) {
    if (split_) direction_ = plant.Reference().direction;
  }
  Modes modes;
  Piece piece;     // the task piece and the stepwise disturbance of the segment
  HeldInput held;  // direct coordinates: the segment's held input

  std::size_t size() const override { return n_; }
  std::size_t witness_count() const override { return plant_.witness_count(); }
  std::vector<CoordinateKind> Kinds() const override { return plant_.Kinds(); }

  void Rhs(double t, std::span<const double> y, std::span<double> dx) const override {
    if (!split_) {
      plant_.Rhs(t, y, modes, piece, held, dx);
      return;
    }
    // z'' = (F_load - F_mesh(x, v)) / m + (k x_c + c v_c) / m along the held force's
    // direction: the held force is in x_c; theta_z' = omega_z and omega_z' = the stage's
    // acceleration: the held one is in omega_c
    const Ref r = Reference(t);
    Shift(y, r, +1.0, shifted_);
    plant_.Rhs(t, shifted_, modes, piece, HeldInput{}, dx);
    const double push = (r.k * r.x + split_->c() * r.v) / split_->m();
    for (const auto& [p, coef] : direction_) {
      dx[2 * p] = y[2 * p + 1];
      dx[2 * p + 1] += coef * push;
    }
    dx[n_ - 2] = y[n_ - 1];
  }
  void Witnesses(double t, std::span<const double> y, std::span<double> g) const override {
    if (!split_) {
      plant_.EvalWitnesses(y, modes, g);
      return;
    }
    Shift(y, Reference(t), +1.0, shifted_);
    plant_.EvalWitnesses(shifted_, modes, g);
  }
  // the plant state of y: y itself in direct coordinates, else shifted into *scratch
  const StateVector& ToPlant(double t, const StateVector& y, StateVector* scratch) const {
    if (!split_) return y;
    scratch->resize(n_);
    Shift(y, Reference(t), +1.0, *scratch);
    return *scratch;
  }
  StateVector FromPlant(double t, const StateVector& x) const {
    if (!split_) return x;
    StateVector y(n_);
    Shift(x, Reference(t), -1.0, y);
    return y;
  }
  // the input held at t, in direct coordinates
  HeldInput HeldAt(double t) const { return split_ ? HeldInput{split_->ForceAt(t), split_->AccelAt(t)} : held; }
  bool split() const { return split_ != nullptr; }

 private:
  // the reference at t: x_c, v_c, theta_c, omega_c (the last two 0 without a speed input)
  struct Ref {
    double x = 0.0, v = 0.0, theta = 0.0, omega = 0.0, k = 0.0;  // k: the reference's stiffness
  };
  Ref Reference(double t) const {
    Ref r;
    split_->At(t, &r.x, &r.v, &r.k);
    if (split_->has_speed()) split_->SpeedAt(t, &r.theta, &r.omega);
    return r;
  }
  // out = y + sign r along the direction; the angle and speed untouched without a speed
  // input (same bits as before it)
  void Shift(std::span<const double> y, const Ref& r, double sign, std::span<double> out) const {
    for (std::size_t i = 0; i < n_; ++i) out[i] = y[i];
    for (const auto& [p, coef] : direction_) {
      out[2 * p] = y[2 * p] + sign * (coef * r.x);
      out[2 * p + 1] = y[2 * p + 1] + sign * (coef * r.v);
    }
    if (split_->has_speed()) {
      out[n_ - 2] = y[n_ - 2] + sign * r.theta;
      out[n_ - 1] = y[n_ - 1] + sign * r.omega;
    }
  }

  const HybridSystem& plant_;
  const InputResponse* split_;
  std::size_t n_;
  std::vector<std::pair<std::size_t, double>> direction_;
  mutable StateVector shifted_;  // scratch: the plant state of y
};

class Driver {
 public:
  // split: the held input's reference response; online: the same object, extended here
  // sample by sample as the controller decides (null for an input given in advance)
  Driver(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics, const TrialInput& input,
         Stepper* stepper, const InputResponse* split, InputResponse* online)
      : plant_(plant), numerics_(numerics), input_(input), stepper_(stepper), sys_(plant, split), online_(online),
        fs_(sampling.rate_Hz), start_(std::chrono::steady_clock::now()) {
    n_samples_ = std::lround(plant.task().horizon_s * fs_) + 1;
    if (!input.u_kN.empty() && static_cast<long>(input.u_kN.size()) != n_samples_)
      throw std::invalid_argument("input sequence has " + std::to_string(input.u_kN.size()) +
                                  " samples, the grid has " + std::to_string(n_samples_));
    if (input.more_inputs.size() + 1 > std::max<std::size_t>(plant.input_count(), 1))
      throw std::invalid_argument("the input has " + std::to_string(input.more_inputs.size() + 1) +
                                  " actuators' sequences, the model takes " + std::to_string(plant.input_count()));
    for (const auto& u : input.more_inputs)
      if (!u.empty() && static_cast<long>(u.size()) != n_samples_)
        throw std::invalid_argument("an actuator's input sequence has " + std::to_string(u.size()) +
                                    " samples, the grid has " + std::to_string(n_samples_));
    if (input.controller && !input.more_inputs.empty())
      throw std::invalid_argument("an online controller drives the first actuator alone");
    x_ = input.x0 ? *input.x0 : plant.InitialState();
    if (x_.size() != plant.size())
      throw std::invalid_argument("initial state has " + std::to_string(x_.size()) + " entries, the model " +
                                  std::to_string(plant.size()));
    sys_.modes = plant.ClassifyModes(x_);
    sys_.held = SampleInput(0);
    for (const Mode& m : sys_.modes) last_flank_.push_back(m.flank);
    n_g_ = plant.witness_count();
    g0_.resize(n_g_);
    g1_.resize(n_g_);
    dir_.resize(n_g_);
    plant.ReserveRecord(static_cast<std::size_t>(n_samples_), &result_.trace);
  }

  TrialResult Run(const std::vector<Segment>& segments) {
    Begin();
    for (const auto& seg : segments) RunSegment(seg);
    return Finish();
  }

  // a trial run piecewise (SteppedTrial): Begin, RunSegment in order, then Finish
  void Begin() {
    if (input_.controller) input_.controller->Reset();
  }
  // the record so far
  const TrialResult& partial() const { return result_; }

  TrialResult Finish() {
    // the applied force's shaft torques; the commanded force is the applied one unless an
    // actuator stands between them (the trial layer then overwrites it)
    auto& tr = result_.trace;
    // the last sample has no decision of its own: the controller's last one holds there
    if (input_.controller && !tr.F_c_N.empty()) tr.F_c_N.back() = plant_.ControlledForce(sys_.held);
    tr.F_cmd_N = tr.F_c_N;
    tr.T_pinion_N_m.resize(tr.F_c_N.size());
    tr.T_gear_N_m.resize(tr.F_c_N.size());
    const auto [r_p, r_g] = plant_.ControlledRadii();
    for (std::size_t k = 0; k < tr.F_c_N.size(); ++k) {
      tr.T_pinion_N_m[k] = r_p * tr.F_c_N[k];
      tr.T_gear_N_m[k] = r_g * tr.F_c_N[k];
    }
    result_.final_state = x_;
    stepper_->AddStats(&result_.stats);
    result_.stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return std::move(result_);
  }

  // a segment: its stage and held input, a restart where the equations jump, then steps.
  // With a sample limit (a stepped trial running ahead) the steps end at the first one that
  // reaches the limit's time: one that goes past it is held (pending()) until the caller
  // says whether its input stayed (Resume) or not (RollBack). True when the segment is done
  bool RunSegment(const Segment& seg, long sample_limit = -1) {
    const double t_end = seg.t_end_s;
    seg_ = seg;
    const Piece prev_piece = sys_.piece;
    const HeldInput prev_held = sys_.held;
    if (seg.stage != sys_.piece.stage && seg.t_begin_s > 0.0)
      result_.events.push_back({t_, EventKind::kStageSwitch, static_cast<int>(sys_.modes[0].flank)});
    sys_.piece = Piece{seg.stage, seg.F_dist_N};
    if (input_.controller) {
      // a controller decides at grid samples; a stop between samples keeps its decision
      if (seg.k_begin >= 0) {
        input_.controller->Act(seg.k_begin, t_, plant_.Controlled(x_), &sys_.held);
        if (online_) online_->Append(sys_.held.F_c_N, sys_.held.a_extra_rad_per_s2);
      }
    } else {
      sys_.held = HeldInput{seg.F_c_N, 0.0, seg.more};
    }
    // restart where the right-hand side jumps, or where the last segment ended with a change
    // the stepper has not seen (a mode change at its stop time, a bridged round-off gap); in
    // split coordinates a change of the held input is no jump
    const bool held_jumps = !sys_.split() && !(sys_.held == prev_held);
    const bool piece_jumps = seg.stage != prev_piece.stage || seg.F_dist_N != prev_piece.F_dist_N;
    if (first_ || dirty_ || piece_jumps || held_jumps) {
      Restart(t_end);
      dirty_ = false;
    } else {
      stepper_->SetStopTime(t_end);
    }
    // sample 0 in the settled mode; a controller's decision written into its sample
    if (seg.k_begin == 0) Emit(0, x_);
    if (input_.controller && seg.k_begin >= 0) PatchHeld(seg.k_begin, sys_.held);
    return StepThrough(sample_limit);
  }

  // a step held past the last advance's limit: the input stayed, so it stands; take it and go
  // on through sample_limit in the same segment. True when the segment is done
  bool Resume(long sample_limit) {
    pending_ = false;
    limit_ = sample_limit;
    const Status s = Absorb(seg_, seg_.t_end_s);
    if (s != Status::kStep) {
      limit_ = -1;
      return s == Status::kDone;
    }
    return StepThrough(sample_limit);
  }

  // a step held past sample k, whose input then changed: it does not stand. Back to the state
  // at k (the held step's dense output; the grid was filled through k from it), in the modes
  // of then, and a restart there
  void RollBack(long k) {
    const double t = GridTime(k);
    try {
      stepper_->StateAt(t, &yk_);
    } catch (const StepperError& e) {
      Fail(e.what());
    }
    t_ = t;
    x_ = sys_.ToPlant(t, yk_, &xk_);
    pending_ = false;
    dirty_ = true;
    ++rollbacks_;
  }
  bool pending() const { return pending_; }
  long rollbacks() const { return rollbacks_; }

 private:
  double GridTime(long k) const { return static_cast<double>(k) / fs_; }
  double InputForce(long k) const {
    return input_.u_kN.empty() ? 0.0 : 1000.0 * input_.u_kN[static_cast<std::size_t>(k)];
  }
  // the inputs held over sample k (without a controller: the trial's own)
  HeldInput SampleInput(long k) const {
    HeldInput h{InputForce(k), 0.0, {}};
    for (std::size_t i = 0; i < input_.more_inputs.size() && i < h.more.size(); ++i)
      if (!input_.more_inputs[i].empty()) h.more[i] = 1000.0 * input_.more_inputs[i][static_cast<std::size_t>(k)];
    return h;
  }
  long next_sample() const { return static_cast<long>(result_.trace.size()); }
  // with a controller the held input (its decision is patched into the sample it takes)
  void Emit(long k, const StateVector& x) {
    plant_.Record(GridTime(k), x, sys_.modes, plant_.ControlledForce(input_.controller ? sys_.held : SampleInput(k)),
                  &result_.trace);
  }
  void EmitThrough(long k_last, const StateVector& x) {
    while (next_sample() <= k_last) Emit(next_sample(), x);
  }
  [[noreturn]] void Fail(const std::string& what) const { Throw(what, sys_.modes); }
  [[noreturn]] void Throw(const std::string& what, const Modes& modes) const {
    throw SolverFailure(what, t_, x_, modes, plant_.Describe(x_, modes));
  }
  // the directions watched in the current modes
  const std::vector<Direction>& Armed() {
    plant_.Directions(sys_.modes, dir_);
    return dir_;
  }

  // restart at (t, x) in the current mode: settled, witnesses re-armed, stop time set
  void Restart(double t_stop) {
    if (!first_) ++result_.stats.reinits;
    first_ = false;
    sys_.modes = Settle(sys_.modes);
    try {
      stepper_->Restart(&sys_, t_, sys_.FromPlant(t_, x_), Armed());
      stepper_->SetStopTime(t_stop);
    } catch (const StepperError& e) {
      Fail(e.what());
    }
  }

  // what a step left: go on, the segment done, or the sample limit reached (the step
  // held if it went past the limit's time)
  enum class Status { kStep, kDone, kLimit };

  bool StepThrough(long sample_limit) {
    limit_ = sample_limit;
    Status s;
    while ((s = StepOnce(seg_, seg_.t_end_s)) == Status::kStep) {
    }
    limit_ = -1;
    return s == Status::kDone;
  }

  // one step and what it left
  Status StepOnce(const Segment& seg, double t_end) {
    // a stop time within round-off of t: a stepper would refuse it; bridge it explicitly
    if (t_end - t_ < 1e-12 * std::max(1.0, std::fabs(t_))) {
      Bridge(seg, t_end);
      return Status::kDone;
    }
    if (!stepper_->LocatesRoots()) plant_.EvalWitnesses(x_, sys_.modes, g0_);
    StepResult& r = step_;
    try {
      stepper_->Step(t_end, &r);
    } catch (const StepperError& e) {
      Fail(e.what());
    }
    if (!stepper_->LocatesRoots()) Isolate(&r);
    return Absorb(seg, t_end);
  }

  // the step just taken (step_): the grid filled from its dense output, its end made the
  // state, a located switch handled; past the sample limit's time it is held instead
  Status Absorb(const Segment& seg, double t_end) {
    StepResult& r = step_;
    // fill the grid up to the time reached from the dense output of this step
    long k_hi = r.at_stop || seg.k_end < 0 ? seg.k_last_inside : seg.k_end;
    if (limit_ >= 0) k_hi = std::min(k_hi, limit_);
    while (next_sample() <= k_hi && GridTime(next_sample()) <= r.t) {
      const double tk = GridTime(next_sample());
      try {
        stepper_->StateAt(tk, &yk_);
      } catch (const StepperError& e) {
        Fail(e.what());
      }
      Emit(next_sample(), sys_.ToPlant(tk, yk_, &xk_));
    }
    if (limit_ >= 0 && r.t > GridTime(limit_)) {
      pending_ = true;
      return Status::kLimit;
    }
    t_ = r.at_stop ? t_end : r.t;
    x_ = sys_.ToPlant(t_, r.y, &xk_);
    for (double v : x_)
      if (!std::isfinite(v)) Fail("the state is no longer finite (the model diverged)");
    if (++steps_ > numerics_.max_steps)
      Fail("step budget exceeded (" + std::to_string(numerics_.max_steps) + " steps)");
    if (r.root) {
      // a located switch: the new mode from the surfaces that fired, then restart there
      sys_.modes = HandleCrossing(sys_.modes, r.roots);
      if (r.at_stop) {
        if (seg.k_end >= 0) EmitThrough(seg.k_end, x_);
        dirty_ = true;  // the new mode is not armed in the stepper yet
        return Status::kDone;
      }
      Restart(t_end);
      return AtLimit() ? Status::kLimit : Status::kStep;
    }
    if (r.at_stop) {
      if (seg.k_end >= 0) Emit(seg.k_end, x_);
      return Status::kDone;
    }
    return AtLimit() ? Status::kLimit : Status::kStep;
  }
  // the state has reached the sample limit's time (the limit's sample is emitted)
  bool AtLimit() const { return limit_ >= 0 && t_ >= GridTime(limit_); }

  // for a stepper that locates no roots: bisect the step for the earliest watched crossing
  void Isolate(StepResult* r) {
    const auto& dir = Armed();
    plant_.EvalWitnesses(sys_.ToPlant(r->t, r->y, &xk_), sys_.modes, g1_);
    result_.stats.witness_evals += 2;
    std::vector<char> crossed = Crossed(g0_, g1_, dir);
    if (!Any(crossed)) return;
    const double t0 = t_, h = r->t - t_;
    double lo = 0.0, hi = h;
    StateVector y_hi = r->y;
    while (hi - lo > numerics_.event_time_tol_s) {
      const double mid = 0.5 * (lo + hi);
      const StateVector ym = stepper_->StateAt(t0 + mid);
      plant_.EvalWitnesses(sys_.ToPlant(t0 + mid, ym, &xk_), sys_.modes, g1_);
      ++result_.stats.witness_evals;
      std::vector<char> c = Crossed(g0_, g1_, dir);
      if (Any(c)) {
        hi = mid;
        y_hi = ym;
        crossed = std::move(c);
      } else {
        lo = mid;
      }
    }
    // switch just past the crossing; the rest of the step is taken in the new mode
    if (hi < h) {
      r->t = t0 + hi;
      r->at_stop = false;
    }
    r->y = y_hi;
    r->root = true;
    r->roots = std::move(crossed);
  }

  // one explicit Euler step across a round-off gap, its witnesses checked across it
  void Bridge(const Segment& seg, double t_end) {
    plant_.EvalWitnesses(x_, sys_.modes, g0_);
    StateVector dx(x_.size());
    plant_.Rhs(t_, x_, sys_.modes, sys_.piece, sys_.HeldAt(t_), dx);
    for (std::size_t i = 0; i < x_.size(); ++i) x_[i] += (t_end - t_) * dx[i];
    ++result_.stats.rhs_evals;
    t_ = t_end;
    plant_.EvalWitnesses(x_, sys_.modes, g1_);
    const std::vector<char> crossed = Crossed(g0_, g1_, Armed());
    if (Any(crossed)) sys_.modes = HandleCrossing(sys_.modes, crossed);
    if (seg.k_end >= 0) EmitThrough(seg.k_end, x_);
    dirty_ = true;  // x moved outside the stepper
  }

  // a crossing was located at t: change the modes of the meshes whose surfaces fired, log
  // events, guard against chattering
  Modes HandleCrossing(const Modes& modes, const std::vector<char>& crossed) {
    Modes next = modes;
    const int n_mesh = static_cast<int>(modes.size());
    for (int m = 0; m < n_mesh; ++m) {
      Crossings c;
      for (Surface s : kSurfaces) c[s] = crossed[WitnessIndex(m, s)] != 0;
      if (!gearilc::Any(c)) continue;
      const Mode& from = modes[static_cast<std::size_t>(m)];
      Mode& to = next[static_cast<std::size_t>(m)];
      to = plant_.Transition(m, from, c);
      const bool gap = c[Surface::kUpperGap] || c[Surface::kLowerGap];
      // one event per surface crossed; a dead-zone crossing takes the clip with it
      for (Surface s : kSurfaces) {
        if (!c[s] || (s == Surface::kTrialForce && gap)) continue;
        Flank& last = last_flank_[static_cast<std::size_t>(m)];
        Event e{t_, KindOf(from, to, last, s), static_cast<int>(to.flank)};
        e.mesh = m;
        if (e.kind == EventKind::kReengagement || e.kind == EventKind::kFlankSwitch) {
          const Impact imp = plant_.ImpactAt(x_, m, to.flank);
          e.approach_velocity_m_per_s = imp.approach_velocity_m_per_s;
          e.impact_energy_J = imp.impact_energy_J;
        }
        result_.events.push_back(e);
        ++result_.stats.root_returns;
        ++n_events_;
        recent_.push_back(t_);
      }
      if (to.flank != Flank::kNone) last_flank_[static_cast<std::size_t>(m)] = to.flank;
    }
    // chattering: too many events in a vanishing interval end the trial with a report
    while (static_cast<int>(recent_.size()) > numerics_.chatter_max_events) recent_.pop_front();
    if (static_cast<int>(recent_.size()) == numerics_.chatter_max_events &&
        recent_.back() - recent_.front() <= numerics_.chatter_window_s)
      Throw("chattering: " + std::to_string(numerics_.chatter_max_events) + " switching events within " +
                std::to_string(numerics_.chatter_window_s) + " s",
            next);
    if (n_events_ > numerics_.max_events) Throw("event budget exceeded (" + std::to_string(numerics_.max_events) + ")", next);
    return next;
  }

  // make the mode agree with the state at a restart: a watched surface already on its far
  // side, or exactly on it and moving across (a root function zero at the restart would
  // never be reported), is handled here
  Modes Settle(Modes modes) {
    const HeldInput held = sys_.HeldAt(t_);
    std::vector<double> g(n_g_), gp(n_g_);
    std::vector<char> pending(n_g_);
    for (int pass = 0; pass < kNumSurfaces * static_cast<int>(modes.size()); ++pass) {
      plant_.EvalWitnesses(x_, modes, g);
      plant_.Directions(modes, dir_);
      const auto& dir = dir_;
      bool zero = false;
      for (std::size_t i = 0; i < n_g_; ++i) {
        pending[i] = (dir[i] == Direction::kRising && g[i] > 0.0) || (dir[i] == Direction::kFalling && g[i] < 0.0);
        zero = zero || (dir[i] != Direction::kInactive && g[i] == 0.0);
      }
      if (zero) {
        // exactly on a surface: probe which way the state moves with a tiny Euler step
        StateVector dx(x_.size()), probe(x_.size());
        plant_.Rhs(t_, x_, modes, sys_.piece, held, dx);
        for (std::size_t j = 0; j < x_.size(); ++j) probe[j] = x_[j] + 1e-9 * dx[j];
        plant_.EvalWitnesses(probe, modes, gp);
        for (std::size_t i = 0; i < n_g_; ++i)
          if (g[i] == 0.0)
            pending[i] = (dir[i] == Direction::kRising && gp[i] > 0.0) || (dir[i] == Direction::kFalling && gp[i] < 0.0);
      }
      if (!Any(pending)) return modes;
      modes = HandleCrossing(modes, pending);
    }
    Throw("the contact mode could not be made consistent with the state", modes);
  }

  void PatchHeld(long k, const HeldInput& held) {
    result_.trace.F_c_N[static_cast<std::size_t>(k)] = plant_.ControlledForce(held);
    result_.trace.a_ctrl_rad_per_s2[static_cast<std::size_t>(k)] = held.a_extra_rad_per_s2;
  }

  const HybridSystem& plant_;
  const Numerics& numerics_;
  const TrialInput& input_;
  Stepper* stepper_;
  SegmentSystem sys_;
  InputResponse* online_;
  double fs_;
  long n_samples_ = 0;
  double t_ = 0.0;
  StateVector x_;
  bool first_ = true, dirty_ = false;
  long steps_ = 0, n_events_ = 0;
  std::vector<Flank> last_flank_;  // per mesh
  std::size_t n_g_ = 0;            // witnesses
  std::vector<double> g0_, g1_;    // witness values at a step's ends (bisection)
  std::vector<Direction> dir_;     // the armed directions
  Segment seg_{};                  // the segment being run
  long limit_ = -1;                // the last sample of this advance (-1: none)
  bool pending_ = false;           // step_ went past limit_'s time and waits for the caller
  long rollbacks_ = 0;             // held steps that did not stand
  StepResult step_;                // scratch reused by every step: the stepper's result,
  StateVector yk_, xk_;            // a sample's integrated state and its plant state
  std::deque<double> recent_;  // times of the latest events, for the chattering guard
  std::chrono::steady_clock::time_point start_;
  TrialResult result_;
};

}  // namespace

// the split reference of a plant: its stiffness following the task where it can and the
// numerics ask for it
static InputResponse MakeResponse(const SplitReference& ref, const Sampling& sampling, const Numerics& numerics) {
  if (numerics.split_follows_stiffness && !ref.along.empty())
    return InputResponse(sampling.rate_Hz, ref.m_kg, ref.k_N_per_m, ref.c_N_s_per_m, ref.along);
  return InputResponse(sampling.rate_Hz, ref.m_kg, ref.k_N_per_m, ref.c_N_s_per_m);
}

TrialResult DriveTrial(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics,
                       const TrialInput& input, Stepper* stepper, bool split) {
  // with the split coordinates the held input needs no stop times: only the stages do (and,
  // for an online controller, every sample, where it decides, but without a restart)
  const bool online = input.controller != nullptr;
  const SplitReference ref = plant.Reference();
  // several actuators, or a first one without a reference oscillator: direct coordinates
  const bool use_split = split && (!input.u_kN.empty() || online) && input.more_inputs.empty() && ref.m_kg > 0.0;
  // (without a reference the response is never used: any oscillator will do)
  InputResponse response = ref.m_kg > 0.0 ? MakeResponse(ref, sampling, numerics)
                                          : InputResponse(sampling.rate_Hz, 1.0, 1.0, 0.0);
  if (use_split) {
    response.Reserve(static_cast<std::size_t>(std::lround(plant.task().horizon_s * sampling.rate_Hz)) + 1);
    // an input given in advance is appended whole; an online controller's as it decides
    if (!online)
      for (double u : input.u_kN) response.Append(1000.0 * u, 0.0);
  }
  const auto segments = use_split ? BuildSegments(plant, sampling, {}, online)
                                  : BuildSegments(plant, sampling, input.u_kN, online, input.more_inputs);
  Driver d(plant, sampling, numerics, input, stepper, use_split ? &response : nullptr,
           use_split && online ? &response : nullptr);
  return d.Run(segments);
}

// a stepped trial: the driver in its online-controller form, run a communication step at a
// time. The trial's own stops (stage switches, disturbance edges) cut its segments as in
// DriveTrial. An advance whose input differs from the last one's cuts one more at its end
// sample: the input is constant over an advance, so inside one the stepper never stops for it.
// An advance whose input stayed runs ahead instead: no stop at its end, the step that passes
// it held until the next advance; if that one's input stays too the step stands (the trial
// then steps as SimulateTrial's with the input known), else the trial goes back to the end
// sample's state and restarts there. The controller is the input its caller last set; in split
// coordinates the reference response is extended sample by sample
struct SteppedTrial::Impl : OnlineController {
  Impl(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics)
      : fs(sampling.rate_Hz), u(std::max<std::size_t>(plant.input_count(), 1), 0.0), u_last(u) {
    const StepperEntry& e = Steppers().at(static_cast<std::size_t>(numerics.integrator));
    stepper = e.make(sampling, numerics);
    const SplitReference ref = plant.Reference();
    // one actuator on a stepper that takes split coordinates: the held input needs no
    // restart (as DriveTrial's online controller); several: direct coordinates
    split = e.split && numerics.zoh_split && u.size() == 1 && ref.m_kg > 0.0;
    if (split) {
      response = MakeResponse(ref, sampling, numerics);
      response.Reserve(static_cast<std::size_t>(std::lround(plant.task().horizon_s * sampling.rate_Hz)) + 1);
    }
    input.controller = this;
    segments = BuildSegments(plant, sampling, {}, false);
    driver = std::make_unique<Driver>(plant, sampling, numerics, input, stepper.get(), split ? &response : nullptr,
                                      nullptr);
    driver->Begin();
    // sample 0 before any advance: the initial state in its classified mode
    const StateVector x0 = plant.InitialState();
    plant.ReserveRecord(1, &initial);
    plant.Record(0.0, x0, plant.ClassifyModes(x0), 0.0, &initial);
  }
  void Reset() override {}
  void Act(long, double, const MeshState&, HeldInput* held) override {
    held->F_c_N = 1000.0 * u[0];
    held->a_extra_rad_per_s2 = 0.0;
    for (std::size_t i = 1; i < u.size() && i - 1 < held->more.size(); ++i) held->more[i - 1] = 1000.0 * u[i];
  }

  // integrate from sample k_from through sample k_to with the input held
  void Advance(long k_from, long k_to) {
    if (split)
      for (long j = k_from; j < k_to; ++j) response.Append(1000.0 * u[0], 0.0);
    const bool stayed = u == u_last;
    u_last = u;
    if (driver->pending()) {
      if (!stayed) {
        driver->RollBack(k_from);
      } else {
        // the held step stands: on through k_to in its segment
        const bool done = driver->Resume(k_to);
        cut = !done;
        if (!done) return;
        ++next;
        if (segments[next - 1].k_end == k_to) return;
      }
    }
    while (next < segments.size()) {
      Segment seg = segments[next];
      if (cut) {  // the rest of a segment the last advance ended inside
        seg.t_begin_s = static_cast<double>(k_from) / fs;
        seg.k_begin = k_from;
      }
      // the segment ends after this advance: run ahead if the input stayed, else cut it at k_to
      const bool beyond = seg.k_end >= 0 ? seg.k_end > k_to : seg.k_last_inside >= k_to;
      if (beyond && !stayed) {
        seg.t_end_s = static_cast<double>(k_to) / fs;
        seg.k_end = k_to;
        seg.k_last_inside = k_to - 1;
      }
      const bool done = driver->RunSegment(seg, beyond && stayed ? k_to : -1);
      if (beyond && stayed && done) throw std::logic_error("a stepped trial ran past its advance's end");
      cut = beyond;
      if (beyond) return;
      ++next;
      if (seg.k_end == k_to) return;
    }
  }

  double fs;
  std::vector<double> u;       // the held input, kilo-units per actuator
  std::vector<double> u_last;  // the last advance's (0 before the first, as the initial hold)
  bool split = false;
  std::unique_ptr<Stepper> stepper;
  InputResponse response;
  TrialInput input;
  std::vector<Segment> segments;  // the trial's own segments
  std::size_t next = 0;           // the next one to run
  bool cut = false;               // the last advance ended inside it
  std::unique_ptr<Driver> driver;
  Trace initial;
  bool started = false;
};

SteppedTrial::SteppedTrial(const HybridSystem& plant, const Sampling& sampling, const Numerics& numerics)
    : impl_(std::make_unique<Impl>(plant, sampling, numerics)),
      n_last_(std::lround(plant.task().horizon_s * sampling.rate_Hz)),
      fs_(sampling.rate_Hz) {}

SteppedTrial::~SteppedTrial() = default;

std::size_t SteppedTrial::input_count() const { return impl_->u.size(); }

void SteppedTrial::SetInput(std::span<const double> u_kN) {
  if (u_kN.size() != impl_->u.size())
    throw std::invalid_argument("the input has " + std::to_string(u_kN.size()) + " actuators' values, the model takes " +
                                std::to_string(impl_->u.size()));
  for (std::size_t i = 0; i < u_kN.size(); ++i)
    if (!std::isfinite(u_kN[i])) throw std::invalid_argument("actuator " + std::to_string(i) + "'s input is not finite");
  for (std::size_t i = 0; i < u_kN.size(); ++i) impl_->u[i] = u_kN[i];
}

void SteppedTrial::AdvanceTo(long k) {
  if (k <= k_ || k > n_last_)
    throw std::invalid_argument("cannot advance from sample " + std::to_string(k_) + " to " + std::to_string(k) +
                                " (the grid ends at " + std::to_string(n_last_) + ")");
  impl_->started = true;
  impl_->Advance(k_, k);
  k_ = k;
}

const Trace& SteppedTrial::trace() const { return impl_->started ? impl_->driver->partial().trace : impl_->initial; }
const std::vector<Event>& SteppedTrial::events() const { return impl_->driver->partial().events; }
long SteppedTrial::rollbacks() const { return impl_->driver->rollbacks(); }

}  // namespace gearilc
