#pragma once
// D_P: remove the mean over the window plateau from the plateau samples only; ramp and
// out-of-window samples are left untouched (Eq. 20).

#include <vector>

namespace gearilc::learner {

inline std::vector<double> RemovePlateauMean(std::vector<double> u, const std::vector<bool>& plateau) {
  double sum = 0.0;
  long n = 0;
  for (std::size_t k = 0; k < u.size(); ++k)
    if (plateau[k]) sum += u[k], ++n;
  if (n == 0) return u;
  const double mean = sum / static_cast<double>(n);
  for (std::size_t k = 0; k < u.size(); ++k)
    if (plateau[k]) u[k] -= mean;
  return u;
}

}  // namespace gearilc::learner
