#include <algorithm>
#include <cstdio>

#include "trial_recorder.hpp"

namespace gearilc {

void Trace::Reserve(std::size_t n) {
  for (auto* v : {&t_s, &x_rel_m, &v_rel_m_per_s, &theta_avg_rad, &omega_avg_rad_per_s, &x_gap_m,
                  &e_m, &k_t_N_per_m, &F_n_N, &F_mesh_N, &F_load_N, &F_c_N, &a_ctrl_rad_per_s2})
    v->reserve(n);
  I_c.reserve(n);
  s_c.reserve(n);
}

void Trace::Append(double t, const State& x, const Observation& o) {
  t_s.push_back(t);
  x_rel_m.push_back(x[0]);
  v_rel_m_per_s.push_back(x[1]);
  theta_avg_rad.push_back(x[2]);
  omega_avg_rad_per_s.push_back(x[3]);
  x_gap_m.push_back(o.x_gap_m);
  e_m.push_back(o.e_m);
  k_t_N_per_m.push_back(o.k_t_N_per_m);
  F_n_N.push_back(o.F_n_N);
  F_mesh_N.push_back(o.F_mesh_N);
  F_load_N.push_back(o.F_load_N);
  F_c_N.push_back(o.F_c_N);
  a_ctrl_rad_per_s2.push_back(0.0);
  I_c.push_back(o.I_c);
  s_c.push_back(o.s_c);
}

std::array<long, kNumEventKinds> TrialResult::EventCounts() const {
  std::array<long, kNumEventKinds> n{};
  for (const auto& e : events) ++n[static_cast<int>(e.kind)];
  return n;
}

namespace {
std::string DescribeFailure(const std::string& what, double t, const State& x, const Mode& m) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s at t = %.9f s; state x_rel = %.6f um, v_rel = %.6g m/s, theta_avg = %.6f rad, "
                "omega_avg = %.6f rad/s; mode flank %+d%s%s",
                what.c_str(), t, x[0] * 1e6, x[1], x[2], x[3], static_cast<int>(m.flank),
                m.clipped ? " clipped" : "", m.floored ? " floored" : "");
  return buf;
}
}  // namespace

SolverFailure::SolverFailure(const std::string& what, double t_s, const State& x, const Mode& mode)
    : std::runtime_error(DescribeFailure(what, t_s, x, mode)), t_s_(t_s), x_(x), mode_(mode) {}

TrialResult SimulateTrial(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                          const TrialInput& input) {
  if (numerics.integrator == IntegratorKind::kRk4) return RunRk4(plant, sampling, numerics, input);
  return RunCvode(plant, sampling, numerics, input);
}

namespace detail {

std::vector<Segment> BuildSegments(const Task& task, const Sampling& sampling,
                                   const std::vector<double>& u_kN, bool every_sample) {
  const double fs = sampling.rate_Hz;
  const long n_last = std::lround(task.horizon_s * fs);
  // breakpoints as grid indices: stage switches and input changes
  std::vector<long> stops = {std::lround(task.accel_end_s * fs), std::lround(task.brake_end_s * fs),
                             n_last};
  if (every_sample) {
    for (long k = 1; k < n_last; ++k) stops.push_back(k);
  } else if (!u_kN.empty()) {
    for (long k = 1; k < n_last; ++k)
      if (u_kN[static_cast<std::size_t>(k)] != u_kN[static_cast<std::size_t>(k - 1)]) stops.push_back(k);
  }
  std::sort(stops.begin(), stops.end());
  stops.erase(std::unique(stops.begin(), stops.end()), stops.end());
  std::vector<Segment> segs;
  // the stage of a segment from the same grid indices as the stops, not from k / fs
  const long k_accel = std::lround(task.accel_end_s * fs), k_brake = std::lround(task.brake_end_s * fs);
  long k0 = 0;
  for (long k1 : stops) {
    if (k1 <= k0 || k1 > n_last) continue;
    const double F = u_kN.empty() ? 0.0 : 1000.0 * u_kN[static_cast<std::size_t>(k0)];
    segs.push_back({k0, k1, k0 >= k_brake ? 2 : (k0 >= k_accel ? 1 : 0), F});
    k0 = k1;
  }
  return segs;
}

TrialRecorder::TrialRecorder(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                             const TrialInput& input)
    : plant_(plant), numerics_(numerics), u_(input.u_kN), fs_(sampling.rate_Hz),
      start_(std::chrono::steady_clock::now()) {
  n_samples_ = std::lround(plant.task().horizon_s * fs_) + 1;
  if (!u_.empty() && static_cast<long>(u_.size()) != n_samples_)
    throw std::invalid_argument("input sequence has " + std::to_string(u_.size()) +
                                " samples, the grid has " + std::to_string(n_samples_));
  const State x0 = input.x0 ? *input.x0 : plant.InitialState();
  last_flank_ = plant.ClassifyMode(x0).flank;
  result_.trace.Reserve(static_cast<std::size_t>(n_samples_));
}

std::array<bool, kNumSurfaces> TrialRecorder::Crossed(const std::array<double, kNumSurfaces>& g0,
                                                      const std::array<double, kNumSurfaces>& g1,
                                                      const std::array<int, kNumSurfaces>& dir) {
  std::array<bool, kNumSurfaces> c{};
  for (int i = 0; i < kNumSurfaces; ++i) {
    if (dir[i] > 0) c[i] = g0[i] < 0.0 && g1[i] >= 0.0;
    else if (dir[i] < 0) c[i] = g0[i] > 0.0 && g1[i] <= 0.0;
  }
  return c;
}

Mode TrialRecorder::HandleCrossing(double t, const State& x, const Mode& mode,
                                   const std::array<bool, kNumSurfaces>& crossed) {
  const Mode next = plant_.Transition(mode, crossed);
  // one event per surface crossed; a dead-zone crossing takes the clip with it
  for (int i = 0; i < kNumSurfaces; ++i) {
    if (!crossed[i]) continue;
    if (i == 2 && (crossed[0] || crossed[1])) continue;
    const auto kind = Plant::KindOf(mode, next, last_flank_, static_cast<Surface>(i));
    result_.events.push_back({t, kind, static_cast<int>(next.flank)});
    ++result_.stats.root_returns;
    ++n_events_;
    recent_.push_back(t);
  }
  if (next.flank != Flank::kNone) last_flank_ = next.flank;
  // chattering: too many events in a vanishing interval end the trial with a report
  while (static_cast<int>(recent_.size()) > numerics_.chatter_max_events) recent_.pop_front();
  if (static_cast<int>(recent_.size()) == numerics_.chatter_max_events &&
      recent_.back() - recent_.front() <= numerics_.chatter_window_s) {
    throw SolverFailure("chattering: " + std::to_string(numerics_.chatter_max_events) +
                            " switching events within " + std::to_string(numerics_.chatter_window_s) +
                            " s",
                        t, x, next);
  }
  if (n_events_ > numerics_.max_events)
    throw SolverFailure("event budget exceeded (" + std::to_string(numerics_.max_events) + ")", t, x,
                        next);
  return next;
}

Mode TrialRecorder::Settle(double t, const State& x, Mode mode, int stage, const HeldInput& held) {
  for (int pass = 0; pass < kNumSurfaces; ++pass) {
    std::array<double, kNumSurfaces> g;
    plant_.Witnesses(x, mode, &g);
    const auto dir = plant_.Directions(mode);
    std::array<bool, kNumSurfaces> pending{};
    bool zero = false;
    for (int i = 0; i < kNumSurfaces; ++i) {
      pending[i] = (dir[i] > 0 && g[i] > 0.0) || (dir[i] < 0 && g[i] < 0.0);
      zero = zero || (dir[i] != 0 && g[i] == 0.0);
    }
    if (zero) {
      // exactly on a surface: probe which way the state moves with a tiny Euler step
      State dx, probe;
      plant_.Rhs(x, mode, stage, held, &dx);
      const double dt = 1e-9;
      for (int j = 0; j < 4; ++j) probe[j] = x[j] + dt * dx[j];
      std::array<double, kNumSurfaces> gp;
      plant_.Witnesses(probe, mode, &gp);
      for (int i = 0; i < kNumSurfaces; ++i)
        if (g[i] == 0.0) pending[i] = (dir[i] > 0 && gp[i] > 0.0) || (dir[i] < 0 && gp[i] < 0.0);
    }
    if (!Any(pending)) return mode;
    mode = HandleCrossing(t, x, mode, pending);
  }
  throw SolverFailure("the contact mode could not be made consistent with the state", t, x, mode);
}

TrialResult TrialRecorder::Finish() {
  result_.stats.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return std::move(result_);
}

}  // namespace detail
}  // namespace gearilc
