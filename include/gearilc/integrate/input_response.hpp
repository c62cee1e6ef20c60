#pragma once
// The exact response of the plant's linear reference to the zero-order-held input, from
// rest, evaluated in closed form at any time:
//   - x_c, the response of the reference oscillator m x'' + c x' + k x = F(t) to the held
//     line-of-action force;
//   - theta_c and omega_c, the double and single integrals of the held speed-channel
//     acceleration (a speed controller's output, section 3.5).
//
// Why: with the input held on each sample the plant's right-hand side jumps at every
// sample boundary, and a multistep method restarts at order 1 after each jump (about 8
// CVODE steps a sample). Integrating z = x_rel - x_c, theta_z = theta - theta_c and
// omega_z = omega - omega_c instead moves every jump into the reference, which is exact:
// z'' = (F_load - F_mesh(z + x_c, z' + v_c, ...) + k x_c + c v_c) / m has no F_c in it and
// omega_z' is the stage acceleration alone, so the equations are continuous across sample
// boundaries. The input still acts exactly as held; only the coordinates the integrator
// sees change. The oscillator is the plant's own linearisation (k_m, c_m, m_eq), so in
// contact the two nearly cancel.
//
// The whole sequence can be given at once (a learning trial's input), or appended sample
// by sample as an online controller decides it; between appends the reference is
// evaluated up to the end of the last sample appended.
//
// The reference's stiffness may follow the task's mesh phase (ReferenceStiffness): k(t) =
// k_m + sum a_n cos(n Z (theta_task(t) + offset) + psi_n), the pair's harmonic stiffness at the
// task's rigid angle. The split is exact for any reference; this one leaves in z only what
// the plant's stiffness at its own phase differs from it by (~1e-3 k_m x_c at the nominal
// DTE, against 0.12 k_m x_c for the mean), and that is what the held input's kinks at the
// sample boundaries reach the integrator through: with the mean, a learning trial's input
// riding its bound took up to 1.58 times the baseline's CVODE steps. No closed form exists for
// a varying stiffness: each sample's response is its Taylor series in the time since the
// sample began, from the series of the stiffness (exp of a quadratic phase by its three-term
// recurrence) and the oscillator's own recurrence. Its terms fall as (r h)^n / n! with
// r = w_n + n_max Z omega_max; the degree is the lowest (18 at the nominal's 10 kHz, r h =
// 1.02) whose first term left out is below 1e-16 of the motion, and above r h = 2 the mean is
// used. A sample's series is computed when the integrator first reaches the sample, from the
// state the previous one ended in; a few are remembered. Past the last sample appended (a
// step that runs ahead of an online input) the last force is held on sample by sample, each
// sample with its own series; those samples stand if the next force appended is the same.
// A task piece that begins inside a sample (a table profile off the grid) is followed from
// the next sample on: k_ref then jumps there by ~1e-6 k_m, which the split absorbs.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "gearilc/model/hybrid_system.hpp"

namespace gearilc {

class InputResponse {
 public:
  static constexpr int kSeriesDegree = 26;
  InputResponse() = default;
  // an empty response, extended by Append (an online controller)
  InputResponse(double fs, double m, double k, double c) : fs_(fs) {
    wn_ = std::sqrt(k / m);
    // any damping below critical gives an exact closed form; cap at half critical
    const double zeta = std::min(c / (2.0 * std::sqrt(k * m)), 0.5);
    sigma_ = zeta * wn_;
    wd_ = wn_ * std::sqrt(1.0 - zeta * zeta);
    k_ = k;
    c_ = 2.0 * zeta * std::sqrt(k * m);
    m_ = m;
    X_ = V_ = {0.0};
  }
  // with the stiffness along the task, where its series converge (else the mean k)
  InputResponse(double fs, double m, double k, double c, const ReferenceStiffness& along)
      : InputResponse(fs, m, k, c) {
    if (along.empty()) return;
    double swing = 0.0, order = 0.0;
    for (const auto& t : along.terms) {
      swing += std::fabs(t.amplitude_N_per_m);
      order = std::max(order, std::fabs(static_cast<double>(t.order)));
    }
    const double h = 1.0 / fs;
    // the series' ratio over a sample: the oscillator's w h and the stiffness's n Z omega h
    // the series' ratio over a sample: k(t) x mixes the oscillator's w with the stiffness's
    // n Z omega, so its terms fall as ((w + n Z omega) h)^j / j!
    const double ratio = (std::sqrt((k + swing) / m) + order * along.teeth * along.omega_max_rad_per_s) * h;
    if (!(ratio <= 2.0) || !(k - swing > 0.0)) return;
    // the lowest degree from 4 (the held force enters at 2) whose first term left out,
    // ratio^(n+1) / (n+1)! of the motion's scale (F / k from rest), is below 1e-16
    degree_ = 4;
    double term = std::pow(ratio, 5) / 120.0;
    while (term > 1e-16 && degree_ < kSeriesDegree) {
      ++degree_;
      term *= ratio / (degree_ + 1);
    }
    along_ = along;
    varying_ = true;
  }
  // F_N[k] acts on [k / fs, (k + 1) / fs)
  InputResponse(const std::vector<double>& F_N, double fs, double m, double k, double c)
      : InputResponse(fs, m, k, c) {
    Reserve(F_N.size());
    for (double F : F_N) Append(F, 0.0);
  }

  void Reserve(std::size_t n) {
    reserve_ = n;
    F_.reserve(n);
    for (auto* v : {&X_, &V_}) v->reserve(n + 1);
  }

  // the input held on the next sample: a force (N) and a speed-channel acceleration (rad/s^2)
  void Append(double F_N, double a_rad_per_s2) {
    const std::size_t i = F_.size();
    F_.push_back(F_N);
    // the speed channel is stored from its first acceleration on (a -0 too, which AccelAt
    // returns as held); before it every acceleration, angle and speed is +0, kept as none
    // (a 200 s trial's force input saves 48 MB)
    if (!accel_ && (a_rad_per_s2 != 0.0 || std::signbit(a_rad_per_s2))) {
      accel_ = true;
      A_.reserve(std::max(reserve_, i + 1));
      A_.assign(i, 0.0);
    }
    if (accel_) A_.push_back(a_rad_per_s2);
    speed_ = speed_ || a_rad_per_s2 != 0.0;
    at_t_ = std::numeric_limits<double>::quiet_NaN();  // a time past the last sample now reads this one
    if (speed_) {
      if (TH_.empty()) {
        for (auto* v : {&TH_, &W_}) v->reserve(std::max(reserve_, i + 1) + 1), v->assign(i + 1, 0.0);
      }
      double th, w;
      SpeedStep(i, 1.0 / fs_, &th, &w);
      TH_.push_back(th);
      W_.push_back(w);
    }
    double x, v;
    if (varying_) {
      // its state at the sample's end when a sample after it is reached. Samples past the
      // last one were read as the last one's force held on (a step past the end): they stand
      // if this force is that one, else they go
      if (i > 0 && F_N != F_[i - 1]) {
        if (X_.size() > i + 1) X_.resize(i + 1), V_.resize(i + 1);
        for (auto& s : ring_)
          if (s.sample != kNone && s.sample >= i) s.sample = kNone;
      }
      return;
    }
    Step(i, 1.0 / fs_, &x, &v);
    // a free response decays through the subnormal doubles, where every operation costs ~100x
    // (a 16 s trial spent half its time there): at rest below 1e-200 m and m/s it is zero,
    // which changes no sum with a displacement or velocity of the plant above 1e-184
    if (std::fabs(x) < kRest && std::fabs(v) < kRest) x = v = 0.0;
    X_.push_back(x);
    V_.push_back(v);
  }

  bool empty() const { return F_.empty(); }
  std::size_t samples() const { return F_.size(); }
  bool has_speed() const { return speed_; }  // a speed-channel acceleration was ever held
  double k() const { return k_; }  // the mean stiffness
  bool varying() const { return varying_; }  // the stiffness follows the task
  double c() const { return c_; }
  double m() const { return m_; }

  // x_c and v_c at time t
  void At(double t, double* x, double* v) const {
    double k;
    At(t, x, v, &k);
  }
  // ... and the reference's stiffness there (the mean unless it follows the task)
  void At(double t, double* x, double* v, double* k) const {
    *k = k_;
    if (F_.empty()) {
      *x = *v = 0.0;
      return;
    }
    if (varying_) {
      // CVODE asks for one time several times a step (the corrector's iterates, the witnesses)
      if (t == at_t_) {
        *x = at_x_, *v = at_v_, *k = at_k_;
        return;
      }
      // past the last sample appended, further samples of its force held (each its own series,
      // never one series past its sample's end)
      const double s = std::floor(t * fs_ + 1e-9);
      const std::size_t i = s <= 0.0 ? 0 : static_cast<std::size_t>(s);
      const double tau = t - static_cast<double>(i) / fs_;
      Reach(i);
      // at rest with no force: 0, and the stiffness does not matter (it multiplies x_c)
      if (AtRest(i)) {
        *x = *v = 0.0;
      } else {
        SeriesOf(i).Eval(tau, x, v, k);
      }
      at_t_ = t, at_x_ = *x, at_v_ = *v, at_k_ = *k;
      return;
    }
    const std::size_t i = SampleOf(t);
    const double tau = t - static_cast<double>(i) / fs_;
    // at rest with no force (before an input starts, or an FMU's master holding 0): the
    // closed form's value, 0, without its exp, cos and sin
    if (AtRest(i)) {
      *x = *v = 0.0;
      return;
    }
    Step(i, tau, x, v);
  }
  // theta_c and omega_c at time t
  void SpeedAt(double t, double* theta, double* omega) const {
    if (!speed_) {
      *theta = *omega = 0.0;
      return;
    }
    const std::size_t i = SampleOf(t);
    SpeedStep(i, t - static_cast<double>(i) / fs_, theta, omega);
  }
  // the input held at time t
  double ForceAt(double t) const { return F_.empty() ? 0.0 : F_[SampleOf(t)]; }
  double AccelAt(double t) const { return accel_ ? A_[SampleOf(t)] : 0.0; }

 private:
  // the sample holding t; a grid time k / fs counts as sample k despite round-off in t fs;
  // past the last sample appended, the last one (so its end is reached continuously)
  std::size_t SampleOf(double t) const {
    const double s = std::floor(t * fs_ + 1e-9);
    const std::size_t i = s <= 0.0 ? 0 : static_cast<std::size_t>(s);
    return std::min(i, F_.size() - 1);
  }

  // exp(-sigma tau), cos(wd tau), sin(wd tau), remembered for the next call with the same
  // tau: CVODE evaluates the right-hand side and the witnesses at one time several times
  // per step (same argument, same bits; one response belongs to one trial, one thread)
  void Decay(double tau, double* e, double* co, double* si) const {
    if (!(tau == memo_tau_)) {
      memo_tau_ = tau;
      memo_e_ = std::exp(-sigma_ * tau);
      memo_co_ = std::cos(wd_ * tau);
      memo_si_ = std::sin(wd_ * tau);
    }
    *e = memo_e_;
    *co = memo_co_;
    *si = memo_si_;
  }

  // closed-form free response plus the static part, tau after the start of sample i
  void Step(std::size_t i, double tau, double* x, double* v) const {
    const double xe = F_[i] / k_;
    const double d0 = X_[i] - xe, v0 = V_[i];
    double e, co, si;
    Decay(tau, &e, &co, &si);
    *x = xe + e * (d0 * co + (v0 + sigma_ * d0) / wd_ * si);
    *v = e * (v0 * co - (sigma_ * v0 + wn_ * wn_ * d0) / wd_ * si);
  }
  // the held acceleration integrated twice, tau after the start of sample i
  void SpeedStep(std::size_t i, double tau, double* theta, double* omega) const {
    *omega = W_[i] + A_[i] * tau;
    *theta = TH_[i] + W_[i] * tau + 0.5 * A_[i] * tau * tau;
  }

  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  // the force held on sample i: past the last one appended, the last one's
  double ForceOf(std::size_t i) const { return i < F_.size() ? F_[i] : F_.back(); }
  // sample i starts at rest with no force on it: its response is 0 throughout (its start known)
  bool AtRest(std::size_t i) const { return ForceOf(i) == 0.0 && X_[i] == 0.0 && V_[i] == 0.0; }

  // one sample's response as a series in tau: x(tau) = sum x_j tau^j, k(tau) = sum k_j tau^j
  struct Series {
    std::size_t sample = kNone;
    int degree = kSeriesDegree;
    std::array<double, kSeriesDegree + 1> x{}, k{};
    void Eval(double tau, double* xo, double* vo, double* ko) const {
      const auto n = static_cast<std::size_t>(degree);
      double xs = x[n], vs = degree * x[n], ks = k[n];
      for (std::size_t j = n - 1; j >= 1; --j) {
        xs = xs * tau + x[j];
        ks = ks * tau + k[j];
        vs = vs * tau + static_cast<double>(j) * x[j];
      }
      *xo = xs * tau + x[0], *vo = vs, *ko = ks * tau + k[0];
    }
  };

  // the sample-start states known through sample i (each from the one before's series)
  void Reach(std::size_t i) const {
    while (X_.size() <= i) {
      const std::size_t j = X_.size() - 1;
      double x = 0.0, v = 0.0, k;
      if (!AtRest(j)) SeriesOf(j).Eval(1.0 / fs_, &x, &v, &k);
      if (std::fabs(x) < kRest && std::fabs(v) < kRest) x = v = 0.0;
      X_.push_back(x);
      V_.push_back(v);
    }
  }

  // sample i's series (its start state known), remembered in a small ring
  const Series& SeriesOf(std::size_t i) const {
    Series& s = ring_[i % ring_.size()];
    if (s.sample == i) return s;
    s.sample = i;
    s.degree = degree_;
    // the task's phase over the sample: p0 + p1 tau + p2 tau^2
    const double t_i = static_cast<double>(i) / fs_;
    std::size_t piece = 0;
    while (piece + 1 < along_.task.size() && along_.task[piece + 1].t_begin_s <= t_i) ++piece;
    const auto& q = along_.task[piece];
    const double d = t_i - q.t_begin_s;
    const double Z = along_.teeth;
    const double p0 = Z * (q.theta_rad + q.omega_rad_per_s * d + 0.5 * q.accel_rad_per_s2 * d * d + along_.angle_offset_rad);
    const double p1 = Z * (q.omega_rad_per_s + q.accel_rad_per_s2 * d), p2 = Z * 0.5 * q.accel_rad_per_s2;
    // E(tau) = exp(i n (p1 tau + p2 tau^2)) per term: (j + 1) e_{j+1} = i n (p1 e_j + 2 p2 e_{j-1}),
    // e_0 = 1; the same for every sample at one speed and acceleration (a constant-speed stage)
    if (!(p1 == e_p1_ && p2 == e_p2_)) {
      e_p1_ = p1, e_p2_ = p2;
      e_.resize(along_.terms.size());
      for (std::size_t h = 0; h < along_.terms.size(); ++h) {
        auto& e = e_[h];
        const double n = along_.terms[h].order;
        e.fill(0.0);
        e[0] = 1.0;  // (re, im) pairs
        for (int j = 0; j < degree_; ++j) {
          const auto J = static_cast<std::size_t>(j);
          const double pr = j > 0 ? e[2 * J - 2] : 0.0, pi = j > 0 ? e[2 * J - 1] : 0.0;
          const double wr = p1 * e[2 * J] + 2.0 * p2 * pr, wi = p1 * e[2 * J + 1] + 2.0 * p2 * pi;
          const double f = n / (j + 1);
          e[2 * J + 2] = -f * wi;
          e[2 * J + 3] = f * wr;
        }
      }
    }
    // A cos(n phi + psi) = Re(A e^{i (n p0 + psi)} E(tau))
    s.k.fill(0.0);
    s.k[0] = k_;
    for (std::size_t h = 0; h < along_.terms.size(); ++h) {
      const auto& term = along_.terms[h];
      const auto& e = e_[h];
      const double arg = term.order * p0 + term.phase_rad;
      const double ac = term.amplitude_N_per_m * std::cos(arg), as = term.amplitude_N_per_m * std::sin(arg);
      for (std::size_t j = 0; j <= static_cast<std::size_t>(degree_); ++j) s.k[j] += ac * e[2 * j] - as * e[2 * j + 1];
    }
    // m x'' + c x' + k(tau) x = F: (j + 2)(j + 1) m x_{j+2} = F [j = 0] - c (j + 1) x_{j+1} - sum k_l x_{j-l}
    s.x[0] = X_[i];
    s.x[1] = V_[i];
    for (int j = 0; j + 2 <= degree_; ++j) {
      double conv = 0.0;
      for (int l = 0; l <= j; ++l) conv += s.k[static_cast<std::size_t>(l)] * s.x[static_cast<std::size_t>(j - l)];
      const double rhs = (j == 0 ? ForceOf(i) : 0.0) - c_ * (j + 1) * s.x[static_cast<std::size_t>(j + 1)] - conv;
      s.x[static_cast<std::size_t>(j + 2)] = rhs / (m_ * (j + 2) * (j + 1));
    }
    return s;
  }

  static constexpr double kRest = 1e-200;
  double fs_ = 1.0, wn_ = 0, sigma_ = 0, wd_ = 1, k_ = 1, c_ = 0, m_ = 1;
  bool speed_ = false;
  mutable double memo_tau_ = std::numeric_limits<double>::quiet_NaN(), memo_e_ = 1, memo_co_ = 1, memo_si_ = 0;
  std::size_t reserve_ = 0;             // the samples to come (Reserve)
  bool accel_ = false;                  // A_ is stored (an acceleration other than +0 was held)
  std::vector<double> F_, A_;           // held force and acceleration per sample (A_: see Append)
  // the reference's state at each sample start (following the task: known as far as reached)
  mutable std::vector<double> X_, V_;
  std::vector<double> TH_, W_;          // the speed channel's angle and speed at each sample start (see Append)
  // the stiffness along the task
  bool varying_ = false;
  int degree_ = kSeriesDegree;  // the series' degree for this sampling period
  ReferenceStiffness along_;
  mutable std::array<Series, 4> ring_;
  mutable double at_t_ = std::numeric_limits<double>::quiet_NaN(), at_x_ = 0.0, at_v_ = 0.0, at_k_ = 0.0;
  // the terms' E series at the speed and acceleration they were last computed for
  mutable std::vector<std::array<double, 2 * (kSeriesDegree + 1)>> e_;
  mutable double e_p1_ = std::numeric_limits<double>::quiet_NaN(), e_p2_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace gearilc
