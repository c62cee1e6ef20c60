#pragma once
// Q_lp: the zero-phase ("symmetric") FFT brick-wall low-pass over the whole record
// (Eq. 20). Every bin of the record's own DFT (length n) whose frequency |f| exceeds the
// cutoff is set to zero, in both halves of the spectrum, so the mask is real and even: no
// phase shift, DC kept.
//
// how it is computed: masking bins |k| <= K of the length-n DFT is the circular
// convolution of the record with the mask's inverse DFT, the periodic Dirichlet kernel
//   h_d = sin(pi (2K + 1) d / n) / (n sin(pi d / n)),   h_0 = (2K + 1) / n,
// which is real and even. A circular convolution of length n is a linear one over lags
// -(n-1)..(n-1), so it is done exactly by one real FFT pair of any length m >= 2n - 1. The
// record has 20001 samples (3 x 59 x 113, awkward for any FFT); m is chosen with small
// factors (40960 = 2^13 x 5 for it) and the kernel's spectrum is computed once. Same DFT
// mask, so the same filter as masking the exact-length DFT, up to round-off; the direct
// DFT is the reference in the tests. The transforms are Eigen's unsupported FFT module (a
// permissive header kissfft) with real input packed as half-length complex.

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

namespace gearilc::learner {

// the smallest m >= n of the form 2^a 3^b 5^c with a >= 2 (real transforms of a multiple of
// four are packed as half-length complex ones) and at most two factors of 3 or 5
inline std::size_t FastFftSize(std::size_t n) {
  std::size_t best = 0;
  for (std::size_t odd : {1u, 3u, 5u, 9u, 15u, 25u}) {
    std::size_t m = 4 * odd;
    while (m < n) m *= 2;
    if (best == 0 || m < best) best = m;
  }
  return best;
}

class LowPass {
 public:
  LowPass(std::size_t n, double fs, double cutoff_Hz) : n_(n) {
    if (n_ == 0) return;
    // K: the highest bin kept (bin j holds frequency j fs / n, bin n - j its negative)
    std::size_t K = 0;
    while (K + 1 <= n_ / 2 && static_cast<double>(K + 1) * fs / static_cast<double>(n_) <= cutoff_Hz) ++K;
    kept_bins_ = K;
    if (2 * K + 1 >= n_) return;  // every bin kept: the identity
    m_ = FastFftSize(2 * n_ - 1);
    fft_.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    // the kernel on the circle of length m: lag d at d, lag -d at m - d
    std::vector<double> g(m_, 0.0);
    const std::uint64_t two_n = 2 * static_cast<std::uint64_t>(n_), width = 2 * K + 1;
    g[0] = static_cast<double>(width) / static_cast<double>(n_);
    for (std::size_t d = 1; d < n_; ++d) {
      const double h = SinPi(width * d % two_n) / (static_cast<double>(n_) * SinPi(d));
      g[d] = h;
      g[m_ - d] = h;
    }
    // the spectrum of a real even sequence is real: keep its real part
    std::vector<std::complex<double>> G(m_ / 2 + 1);
    fft_.fwd(G.data(), g.data(), static_cast<Eigen::Index>(m_));
    kernel_.resize(G.size());
    for (std::size_t k = 0; k < G.size(); ++k) kernel_[k] = G[k].real() / static_cast<double>(m_);
    fft_.SetFlag(Eigen::FFT<double>::Unscaled);  // the 1/m is in the kernel
  }

  std::vector<double> Apply(const std::vector<double>& x) const {
    if (m_ == 0) return x;  // identity (or empty)
    std::vector<double> buf(m_, 0.0);
    std::copy(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n_), buf.begin());
    std::vector<std::complex<double>> X(m_ / 2 + 1);
    fft_.fwd(X.data(), buf.data(), static_cast<Eigen::Index>(m_));
    for (std::size_t k = 0; k < X.size(); ++k) X[k] *= kernel_[k];
    fft_.inv(buf.data(), X.data(), static_cast<Eigen::Index>(m_));
    buf.resize(n_);
    return buf;
  }

  std::size_t size() const { return n_; }
  std::size_t kept_bins() const { return kept_bins_; }  // K: bins 0..K and n-K..n-1 pass
  std::size_t transform_size() const { return m_; }     // 0 when the filter is the identity

 private:
  // sin(pi q / n) for an integer q in [0, 2n), reduced so the argument is at most pi / 2
  double SinPi(std::uint64_t q) const {
    const std::uint64_t n = n_;
    const double sign = q >= n ? -1.0 : 1.0;
    if (q >= n) q -= n;
    if (2 * q > n) q = n - q;
    return sign * std::sin(3.141592653589793 * static_cast<double>(q) / static_cast<double>(n));
  }

  std::size_t n_, m_ = 0, kept_bins_ = 0;
  std::vector<double> kernel_;      // the kernel's half spectrum, real, scaled by 1/m
  mutable Eigen::FFT<double> fft_;  // caches its plans; one per learner, not shared across threads
};

}  // namespace gearilc::learner
