#pragma once
// Q_lp: the zero-phase ("symmetric") FFT brick-wall low-pass over the whole record
// (Eq. 20). Every bin whose frequency |f| exceeds the cutoff is set to zero, in both
// halves of the spectrum, so the mask is real and even: no phase shift, DC kept.
// Eigen's unsupported FFT (a permissive header kissfft) does the transforms.

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <vector>

namespace gearilc::learner {

class LowPass {
 public:
  LowPass(std::size_t n, double fs, double cutoff_Hz) : n_(n), keep_(n) {
    for (std::size_t k = 0; k < n; ++k) {
      // bin k holds frequency k fs / n, and bin n - k its negative
      const std::size_t j = k <= n / 2 ? k : n - k;
      keep_[k] = static_cast<double>(j) * fs / static_cast<double>(n) <= cutoff_Hz;
    }
  }

  std::vector<double> Apply(const std::vector<double>& x) const {
    std::vector<std::complex<double>> in(x.begin(), x.end()), spec, out;
    fft_.fwd(spec, in);
    for (std::size_t k = 0; k < n_; ++k)
      if (!keep_[k]) spec[k] = 0.0;
    fft_.inv(out, spec);
    std::vector<double> y(n_);
    for (std::size_t k = 0; k < n_; ++k) y[k] = out[k].real();
    return y;
  }

  std::size_t size() const { return n_; }

 private:
  std::size_t n_;
  std::vector<bool> keep_;
  mutable Eigen::FFT<double> fft_;  // caches its plans; one per learner, not shared across threads
};

}  // namespace gearilc::learner
