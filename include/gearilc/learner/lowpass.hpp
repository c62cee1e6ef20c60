#pragma once
// Q_lp: the zero-phase ("symmetric") FFT brick-wall low-pass over the whole record
// (Eq. 20). Every bin whose frequency |f| exceeds the cutoff is set to zero, in both
// halves of the spectrum, so the mask is real and even: no phase shift, DC kept.
//
// The record has 20001 samples (3 x 59 x 113), a length for which a mixed-radix FFT falls
// back to slow generic butterflies. The DFT of that exact length is therefore computed by
// Bluestein's chirp-z identity, nk = (n^2 + k^2 - (k - n)^2) / 2, as a circular convolution
// done with power-of-two FFTs (Eigen's unsupported FFT module, a permissive header kissfft).
// It is the same DFT, so the same brick wall; lengths that are already powers of two use
// the FFT directly.

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

namespace gearilc::learner {

// the DFT of one fixed length n, X_k = sum_j x_j exp(-2 pi i j k / n), and its inverse
class Dft {
 public:
  explicit Dft(std::size_t n) : n_(n) {
    if (n_ == 0 || (n_ & (n_ - 1)) == 0) {
      m_ = n_;
      return;  // power of two: direct FFT
    }
    m_ = 1;
    while (m_ < 2 * n_ - 1) m_ <<= 1;
    // chirp w_j = exp(i pi j^2 / n), with j^2 reduced mod 2n in integers so the phase is exact
    chirp_.resize(n_);
    const std::uint64_t two_n = 2 * static_cast<std::uint64_t>(n_);
    for (std::size_t j = 0; j < n_; ++j) {
      const std::uint64_t q = (static_cast<std::uint64_t>(j) * j) % two_n;
      const double a = 3.141592653589793 * static_cast<double>(q) / static_cast<double>(n_);
      chirp_[j] = {std::cos(a), std::sin(a)};
    }
    // the convolution kernel b_j = w_j on the circle of length m, and its transform
    std::vector<std::complex<double>> b(m_, 0.0);
    for (std::size_t j = 0; j < n_; ++j) {
      b[j] = chirp_[j];
      if (j) b[m_ - j] = chirp_[j];
    }
    fft_.fwd(kernel_, b);
  }

  // forward (sign -1) or inverse without the 1/n (sign +1)
  void Transform(const std::vector<std::complex<double>>& x, std::vector<std::complex<double>>* out,
                 bool inverse) const {
    if (chirp_.empty()) {
      if (!inverse) {
        fft_.fwd(*out, x);
      } else {
        fft_.inv(*out, x);
        for (auto& v : *out) v *= static_cast<double>(n_);  // Eigen's inverse is scaled
      }
      return;
    }
    // a_j = x_j conj(w_j) (forward) or x_j w_j (inverse), zero-padded to m
    std::vector<std::complex<double>> a(m_, 0.0), A, c;
    for (std::size_t j = 0; j < n_; ++j) a[j] = x[j] * (inverse ? chirp_[j] : std::conj(chirp_[j]));
    fft_.fwd(A, a);
    for (std::size_t j = 0; j < m_; ++j) A[j] *= inverse ? kernel_conj(j) : kernel_[j];
    fft_.inv(c, A);
    out->resize(n_);
    for (std::size_t k = 0; k < n_; ++k) (*out)[k] = c[k] * (inverse ? chirp_[k] : std::conj(chirp_[k]));
  }

  std::size_t size() const { return n_; }

 private:
  // the transform of conj(b) is conj of the transform of b reversed: conj(B[(m - j) % m])
  std::complex<double> kernel_conj(std::size_t j) const { return std::conj(kernel_[(m_ - j) % m_]); }

  std::size_t n_, m_ = 0;
  std::vector<std::complex<double>> chirp_, kernel_;
  mutable Eigen::FFT<double> fft_;  // caches its plans; one per learner, not shared across threads
};

class LowPass {
 public:
  LowPass(std::size_t n, double fs, double cutoff_Hz) : n_(n), keep_(n), dft_(n) {
    for (std::size_t k = 0; k < n; ++k) {
      // bin k holds frequency k fs / n, and bin n - k its negative
      const std::size_t j = k <= n / 2 ? k : n - k;
      keep_[k] = static_cast<double>(j) * fs / static_cast<double>(n) <= cutoff_Hz;
    }
  }

  std::vector<double> Apply(const std::vector<double>& x) const {
    std::vector<std::complex<double>> in(x.begin(), x.end()), spec, out;
    dft_.Transform(in, &spec, false);
    for (std::size_t k = 0; k < n_; ++k)
      if (!keep_[k]) spec[k] = 0.0;
    dft_.Transform(spec, &out, true);
    std::vector<double> y(n_);
    const double scale = 1.0 / static_cast<double>(n_);
    for (std::size_t k = 0; k < n_; ++k) y[k] = out[k].real() * scale;
    return y;
  }

  std::size_t size() const { return n_; }

 private:
  std::size_t n_;
  std::vector<bool> keep_;
  Dft dft_;
};

}  // namespace gearilc::learner
