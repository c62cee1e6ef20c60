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

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gearilc {

class InputResponse {
 public:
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
    X_ = V_ = TH_ = W_ = {0.0};
  }
  // F_N[k] acts on [k / fs, (k + 1) / fs)
  InputResponse(const std::vector<double>& F_N, double fs, double m, double k, double c)
      : InputResponse(fs, m, k, c) {
    Reserve(F_N.size());
    for (double F : F_N) Append(F, 0.0);
  }

  void Reserve(std::size_t n) {
    for (auto* v : {&F_, &A_}) v->reserve(n);
    for (auto* v : {&X_, &V_, &TH_, &W_}) v->reserve(n + 1);
  }

  // the input held on the next sample: a force (N) and a speed-channel acceleration (rad/s^2)
  void Append(double F_N, double a_rad_per_s2) {
    const std::size_t i = F_.size();
    F_.push_back(F_N);
    A_.push_back(a_rad_per_s2);
    speed_ = speed_ || a_rad_per_s2 != 0.0;
    double x, v, th, w;
    Step(i, 1.0 / fs_, &x, &v);
    // a free response decays through the subnormal doubles, where every operation costs ~100x
    // (a 16 s trial spent half its time there): at rest below 1e-200 m and m/s it is zero,
    // which changes no sum with a displacement or velocity of the plant above 1e-184
    if (std::fabs(x) < kRest && std::fabs(v) < kRest) x = v = 0.0;
    SpeedStep(i, 1.0 / fs_, &th, &w);
    X_.push_back(x);
    V_.push_back(v);
    TH_.push_back(th);
    W_.push_back(w);
  }

  bool empty() const { return F_.empty(); }
  std::size_t samples() const { return F_.size(); }
  bool has_speed() const { return speed_; }  // a speed-channel acceleration was ever held
  double k() const { return k_; }
  double c() const { return c_; }
  double m() const { return m_; }

  // x_c and v_c at time t
  void At(double t, double* x, double* v) const {
    if (F_.empty()) {
      *x = *v = 0.0;
      return;
    }
    const std::size_t i = SampleOf(t);
    // at rest with no force (before an input starts, or an FMU's master holding 0): the
    // closed form's value, 0, without its exp, cos and sin
    if (F_[i] == 0.0 && X_[i] == 0.0 && V_[i] == 0.0) {
      *x = *v = 0.0;
      return;
    }
    Step(i, t - static_cast<double>(i) / fs_, x, v);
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
  double AccelAt(double t) const { return F_.empty() ? 0.0 : A_[SampleOf(t)]; }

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

  static constexpr double kRest = 1e-200;
  double fs_ = 1.0, wn_ = 0, sigma_ = 0, wd_ = 1, k_ = 1, c_ = 0, m_ = 1;
  bool speed_ = false;
  mutable double memo_tau_ = std::numeric_limits<double>::quiet_NaN(), memo_e_ = 1, memo_co_ = 1, memo_si_ = 0;
  std::vector<double> F_, A_;           // held force and acceleration per sample
  std::vector<double> X_, V_, TH_, W_;  // the reference's state at each sample start
};

}  // namespace gearilc
