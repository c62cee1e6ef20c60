#pragma once
// The raised-cosine application and learning window w and its plateau P (Eq. 19-20).
// Support [start, end], a half-cosine ramp of ramp_s at each end, 1 on the plateau
// [start + ramp, end - ramp], 0 outside the support.

#include <cmath>
#include <cstddef>
#include <vector>

namespace gearilc::learner {

struct Window {
  std::vector<double> w;     // window value per grid sample
  std::vector<bool> plateau;  // sample in P
};

inline double RaisedCosine(double t, double start, double end, double ramp) {
  constexpr double kPi = 3.141592653589793;
  if (t < start || t > end) return 0.0;
  if (ramp > 0.0 && t < start + ramp) return 0.5 * (1.0 - std::cos(kPi * (t - start) / ramp));
  if (ramp > 0.0 && t > end - ramp) return 0.5 * (1.0 + std::cos(kPi * (t - (end - ramp)) / ramp));
  return 1.0;
}

// window on the grid t_k = k / fs, k = 0 .. n - 1; plateau membership with a round-off margin
inline Window MakeWindow(std::size_t n, double fs, double start, double end, double ramp) {
  Window out;
  out.w.resize(n);
  out.plateau.resize(n);
  const double eps = 1e-9 / fs;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / fs;
    out.w[k] = RaisedCosine(t, start, end, ramp);
    out.plateau[k] = t >= start + ramp - eps && t <= end - ramp + eps;
  }
  return out;
}

}  // namespace gearilc::learner
