#pragma once
// Pi_U: amplitude projection onto [u_min, u_max]. Pi_V: the sequential adjacent-sample
// increment projection, a forward pass from k = 1 that clamps u[k] into
// [u[k-1] - dv, u[k-1] + dv]. Applied in that order (Eq. 20); Pi_V keeps Pi_U's box because
// each clamped value lies between two values inside it.

#include <algorithm>
#include <cmath>
#include <vector>

namespace gearilc::learner {

inline std::vector<double> ProjectAmplitude(std::vector<double> u, double u_min, double u_max) {
  for (double& v : u) v = std::clamp(v, u_min, u_max);
  return u;
}

inline std::vector<double> ProjectIncrement(std::vector<double> u, double dv) {
  for (std::size_t k = 1; k < u.size(); ++k) u[k] = std::clamp(u[k], u[k - 1] - dv, u[k - 1] + dv);
  return u;
}

// largest |u[k]| and |u[k] - u[k-1]|
inline double MaxAbs(const std::vector<double>& u) {
  double m = 0.0;
  for (double v : u) m = std::max(m, std::fabs(v));
  return m;
}
inline double MaxIncrement(const std::vector<double>& u) {
  double m = 0.0;
  for (std::size_t k = 1; k < u.size(); ++k) m = std::max(m, std::fabs(u[k] - u[k - 1]));
  return m;
}

}  // namespace gearilc::learner
