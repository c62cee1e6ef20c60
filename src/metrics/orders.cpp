#include "gearilc/metrics/orders.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <utility>

namespace gearilc {

ExcitedOrders ExcitedOrdersOf(const GearParams& gear) {
  ExcitedOrders out;
  const double zp = gear.teeth_pinion;
  if (gear.teeth_pinion <= 0) return out;
  for (int n = 1; n <= 3; ++n) out.mesh.push_back(n * zp);
  std::vector<double> others;
  auto mesh_order = [&](int n) {
    if (n > 3) others.push_back(n * zp);
  };
  if (gear.stiffness_model == StiffnessModel::kHarmonics) {
    for (const auto& h : gear.harmonics) mesh_order(h.order);
  } else {
    mesh_order(4);  // a tabulated or ISO mesh period: its fourth harmonic beside the three
  }
  for (const auto& h : gear.te_harmonics) mesh_order(h.order);
  for (const auto& t : gear.te_long_period) {
    if (t.per == TePer::kPinion) {
      others.push_back(t.order);
    } else {
      // order n of the gear is n Z_p / Z_g of the pinion: it repeats after Z_g / gcd(n Z_p, Z_g) revolutions
      const long num = static_cast<long>(t.order) * gear.teeth_pinion, den = gear.teeth_gear;
      others.push_back(static_cast<double>(num) / static_cast<double>(den));
      out.period_revs = std::lcm(out.period_revs, den / std::gcd(num, den));
    }
  }
  if (!gear.te_table.empty())
    for (int n = 1; n <= 4; ++n) others.push_back(n);
  std::sort(others.begin(), others.end());
  for (double o : others) {
    const bool mesh = std::find(out.mesh.begin(), out.mesh.end(), o) != out.mesh.end();
    if (o > 0.0 && !mesh && (out.others.empty() || out.others.back() != o)) out.others.push_back(o);
  }
  return out;
}

std::vector<double> OrderAmplitudes(const std::vector<double>& y, const std::vector<double>& theta, std::size_t k0,
                                    std::size_t k1, const std::vector<double>& orders) {
  const std::size_t m = 2 * orders.size() + 1;  // sin and cos per order, and the mean
  std::vector<double> A(m * m, 0.0), b(m, 0.0), row(m);
  // the normal equations, summed in sample order (reproducible)
  for (std::size_t k = k0; k <= k1 && k < y.size(); ++k) {
    row[0] = 1.0;
    for (std::size_t i = 0; i < orders.size(); ++i) {
      const double ph = orders[i] * theta[k];
      row[1 + 2 * i] = std::sin(ph);
      row[2 + 2 * i] = std::cos(ph);
    }
    for (std::size_t r = 0; r < m; ++r) {
      b[r] += row[r] * y[k];
      for (std::size_t c = 0; c < m; ++c) A[r * m + c] += row[r] * row[c];
    }
  }
  // Gaussian elimination with partial pivoting on the small symmetric system
  for (std::size_t c = 0; c < m; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < m; ++r)
      if (std::fabs(A[r * m + c]) > std::fabs(A[p * m + c])) p = r;
    if (A[p * m + c] == 0.0) return std::vector<double>(orders.size(), 0.0);  // no samples
    if (p != c) {
      for (std::size_t j = 0; j < m; ++j) std::swap(A[c * m + j], A[p * m + j]);
      std::swap(b[c], b[p]);
    }
    for (std::size_t r = c + 1; r < m; ++r) {
      const double f = A[r * m + c] / A[c * m + c];
      for (std::size_t j = c; j < m; ++j) A[r * m + j] -= f * A[c * m + j];
      b[r] -= f * b[c];
    }
  }
  std::vector<double> x(m);
  for (std::size_t r = m; r-- > 0;) {
    double s = b[r];
    for (std::size_t j = r + 1; j < m; ++j) s -= A[r * m + j] * x[j];
    x[r] = s / A[r * m + r];
  }
  std::vector<double> amp(orders.size());
  for (std::size_t i = 0; i < orders.size(); ++i) amp[i] = std::hypot(x[1 + 2 * i], x[2 + 2 * i]);
  return amp;
}

namespace {

constexpr int kStencil = 8;  // Lagrange points: error ~ (omega h)^8 / 8!, 1e-4 at 8 samples per period

// the Lagrange weights of nodes 0..7 at x, and their derivatives
void LagrangeWeights(double x, double* w, double* dw) {
  for (int j = 0; j < kStencil; ++j) {
    double prod = 1.0, deriv = 0.0;
    for (int m = 0; m < kStencil; ++m) {
      if (m == j) continue;
      const double scale = 1.0 / (j - m);
      // d/dx of prod * (x - m) scale, by the product rule
      deriv = deriv * (x - m) * scale + prod * scale;
      prod *= (x - m) * scale;
    }
    w[j] = prod;
    dw[j] = deriv;
  }
}

// y at the time where theta reaches a, between samples k and k + 1 of uniformly sampled
// records: theta's interpolant inverted by Newton's method, then y's interpolant there
double ValueAtPhase(const std::vector<double>& y, const std::vector<double>& theta, std::size_t k, double a) {
  const double f0 = (a - theta[k]) / (theta[k + 1] - theta[k]);
  if (y.size() < kStencil || theta.size() < kStencil) return y[k] + f0 * (y[k + 1] - y[k]);
  const std::size_t b = std::min(k >= 3 ? k - 3 : 0, y.size() - kStencil);  // stencil b .. b + 7
  const double lo = static_cast<double>(k - b), hi = lo + 1.0;
  double x = lo + f0, w[kStencil], dw[kStencil];
  for (int it = 0; it < 4; ++it) {
    LagrangeWeights(x, w, dw);
    double p = -a, dp = 0.0;
    for (int j = 0; j < kStencil; ++j) {
      p += w[j] * theta[b + j];
      dp += dw[j] * theta[b + j];
    }
    if (!(dp > 0.0)) break;
    x = std::clamp(x - p / dp, lo, hi);
  }
  LagrangeWeights(x, w, dw);
  double v = 0.0;
  for (int j = 0; j < kStencil; ++j) v += w[j] * y[b + j];
  return v;
}

}  // namespace

OrderSpectrum ComputeOrderSpectrum(const std::vector<double>& y, const std::vector<double>& theta, std::size_t k0,
                                   std::size_t k1, int samples_per_rev, double max_order, long period_revs) {
  OrderSpectrum out;
  constexpr double kTwoPi = 6.283185307179586;
  if (k1 >= y.size() || k1 >= theta.size() || k1 <= k0) return out;
  for (std::size_t k = k0 + 1; k <= k1; ++k)
    if (!(theta[k] > theta[k - 1])) return out;  // order tracking needs a turning shaft
  long revs = static_cast<long>(std::floor((theta[k1] - theta[k0]) / kTwoPi));
  if (revs < 1) return out;
  if (period_revs > 1 && revs >= period_revs) revs -= revs % period_revs;  // whole periods of every order
  const std::size_t n = static_cast<std::size_t>(revs) * static_cast<std::size_t>(samples_per_rev);
  // the angle-domain record: y where theta passes each angle of the uniform grid
  std::vector<double> r(n);
  std::size_t k = k0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = theta[k0] + kTwoPi * static_cast<double>(i) / samples_per_rev;
    while (k + 1 < k1 && theta[k + 1] <= a) ++k;
    r[i] = ValueAtPhase(y, theta, k, a);
  }
  double mean = 0.0;
  for (double v : r) mean += v;
  mean /= static_cast<double>(n);
  for (double& v : r) v -= mean;
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> X;
  fft.fwd(X, r);
  const std::size_t bins = std::min<std::size_t>(n / 2, static_cast<std::size_t>(std::floor(max_order * revs)));
  for (std::size_t j = 0; j <= bins; ++j) {
    out.order.push_back(static_cast<double>(j) / static_cast<double>(revs));
    out.amplitude.push_back((j == 0 ? 1.0 : 2.0) * std::abs(X[j]) / static_cast<double>(n));
  }
  out.revolutions = static_cast<double>(revs);
  return out;
}

}  // namespace gearilc
