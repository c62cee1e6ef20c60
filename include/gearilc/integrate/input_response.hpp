#pragma once
// The exact response x_c of a linear reference oscillator m x'' + c x' + k x = F(t) to the
// zero-order-held input force, from rest, evaluated in closed form at any time.
//
// Why: with the input held on each sample the plant's right-hand side jumps at every
// sample boundary, and a multistep method restarts at order 1 after each jump (about 8
// CVODE steps a sample). Integrating z = x_rel - x_c instead moves every jump into x_c,
// which is exact: z'' = (F_load - F_mesh(z + x_c, z' + v_c) + k x_c + c v_c) / m has no
// F_c in it and is continuous across sample boundaries. The input still acts exactly as
// held; only the coordinate the integrator sees changes. The reference is the plant's own
// linearisation (k_m, c_m, m_eq), so in contact the two nearly cancel.

#include <cmath>
#include <vector>

namespace gearilc {

class InputResponse {
 public:
  InputResponse() = default;
  // F_N[k] acts on [k / fs, (k + 1) / fs)
  InputResponse(const std::vector<double>& F_N, double fs, double m, double k, double c) : fs_(fs), F_(F_N) {
    wn_ = std::sqrt(k / m);
    // any damping below critical gives an exact closed form; cap at half critical
    const double zeta = std::min(c / (2.0 * std::sqrt(k * m)), 0.5);
    sigma_ = zeta * wn_;
    wd_ = wn_ * std::sqrt(1.0 - zeta * zeta);
    k_ = k;
    c_ = 2.0 * zeta * std::sqrt(k * m);
    m_ = m;
    X_.resize(F_.size() + 1);
    V_.resize(F_.size() + 1);
    X_[0] = V_[0] = 0.0;
    for (std::size_t i = 0; i < F_.size(); ++i) Step(i, 1.0 / fs_, &X_[i + 1], &V_[i + 1]);
  }

  bool empty() const { return F_.empty(); }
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
    Step(i, t - static_cast<double>(i) / fs_, x, v);
  }
  // the held force at time t
  double ForceAt(double t) const {
    return F_.empty() ? 0.0 : F_[SampleOf(t)];
  }

 private:
  // the sample holding t; a grid time k / fs counts as sample k despite round-off in t fs
  std::size_t SampleOf(double t) const {
    const double s = std::floor(t * fs_ + 1e-9);
    const std::size_t i = s <= 0.0 ? 0 : static_cast<std::size_t>(s);
    return std::min(i, F_.size() - 1);
  }

  // closed-form free response plus the static part, tau after the start of sample i
  void Step(std::size_t i, double tau, double* x, double* v) const {
    const double xe = F_[i] / k_;
    const double d0 = X_[i] - xe, v0 = V_[i];
    const double e = std::exp(-sigma_ * tau), co = std::cos(wd_ * tau), si = std::sin(wd_ * tau);
    *x = xe + e * (d0 * co + (v0 + sigma_ * d0) / wd_ * si);
    *v = e * (v0 * co - (sigma_ * v0 + wn_ * wn_ * d0) / wd_ * si);
  }

  double fs_ = 1.0, wn_ = 0, sigma_ = 0, wd_ = 1, k_ = 1, c_ = 0, m_ = 1;
  std::vector<double> F_, X_, V_;  // force per sample; state at each sample start
};

}  // namespace gearilc
