// Q_lp: passes the first mesh band, removes the second, zero phase, keeps DC.
// Test tones sit on FFT bins of the 20001-sample record (periodic over it): a brick-wall
// filter on a tone that is not periodic over the record leaks by design.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>

#include "gearilc/learner/lowpass.hpp"

using gearilc::learner::LowPass;

namespace {
constexpr std::size_t kN = 20001;
constexpr double kFs = 10000.0;
// a tone on the bin nearest f_Hz, with phase
std::vector<double> Tone(double f_Hz, double phase, double amp = 1.0) {
  const double bin = std::round(f_Hz * kN / kFs);
  std::vector<double> x(kN);
  for (std::size_t k = 0; k < kN; ++k) x[k] = amp * std::cos(2 * M_PI * bin * k / kN + phase);
  return x;
}
double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}
}  // namespace

TEST_CASE("low-pass passes a 300 Hz tone to within 1e-9 relative", "[learner][lowpass]") {
  const LowPass lp(kN, kFs, 650.0);
  const auto x = Tone(300.0, 0.7);
  CHECK(MaxAbsDiff(lp.Apply(x), x) < 1e-9);
}

TEST_CASE("low-pass removes a 1 kHz tone to below 1e-9", "[learner][lowpass]") {
  const LowPass lp(kN, kFs, 650.0);
  const auto y = lp.Apply(Tone(1000.0, 0.3));
  double m = 0;
  for (double v : y) m = std::max(m, std::fabs(v));
  CHECK(m < 1e-9);
}

TEST_CASE("low-pass has zero phase and keeps DC", "[learner][lowpass]") {
  const LowPass lp(kN, kFs, 650.0);
  // a mix of a pass-band tone with a phase, a stop-band tone and DC: only the stop-band goes
  auto pass = Tone(400.0, 1.1);
  auto stop = Tone(800.0, -0.4);
  std::vector<double> x(kN), expect(kN);
  for (std::size_t k = 0; k < kN; ++k) {
    x[k] = 2.5 + pass[k] + stop[k];
    expect[k] = 2.5 + pass[k];
  }
  CHECK(MaxAbsDiff(lp.Apply(x), expect) < 1e-9);
  // a pulse symmetric about the centre stays symmetric: no phase shift, no delay
  std::vector<double> pulse(kN, 0.0);
  for (std::size_t k = 9900; k <= 10100; ++k) pulse[k] = 1.0;
  const auto y = lp.Apply(pulse);
  for (std::size_t d = 0; d < 3000; ++d) REQUIRE(std::fabs(y[10000 + d] - y[10000 - d]) < 1e-12);
  // the cutoff is a brick wall: bins just inside pass, just outside are removed
  CHECK(MaxAbsDiff(lp.Apply(Tone(649.0, 0.0)), Tone(649.0, 0.0)) < 1e-9);
}

// the reference: mask the exact-length DFT, computed directly in O(n^2) with exact phases
std::vector<double> DirectBrickWall(const std::vector<double>& x, double fs, double cutoff_Hz) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> X(n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j) X[k] += x[j] * std::polar(1.0, -2 * M_PI * double((j * k) % n) / n);
  for (std::size_t k = 0; k < n; ++k)
    if (double(std::min(k, n - k)) * fs / double(n) > cutoff_Hz) X[k] = 0.0;
  std::vector<double> y(n);
  for (std::size_t j = 0; j < n; ++j) {
    std::complex<double> s = 0;
    for (std::size_t k = 0; k < n; ++k) s += X[k] * std::polar(1.0, 2 * M_PI * double((j * k) % n) / n);
    y[j] = s.real() / double(n);
  }
  return y;
}

TEST_CASE("the low-pass equals the direct-DFT brick wall on awkward lengths", "[learner][lowpass]") {
  // odd, prime, a power of two, even with a Nyquist bin, 3 x 59; cutoffs on and between bins
  for (std::size_t n : {97u, 1001u, 1024u, 1000u, 3u * 59u, 2u}) {
    for (double cutoff : {0.0, 31.0, 100.0, 249.9, 500.0, 1e9}) {
      const double fs = 1000.0;
      std::vector<double> x(n);
      for (std::size_t j = 0; j < n; ++j) x[j] = std::sin(0.3 * j) + 0.01 * j + std::cos(1.7 * j * j);
      const LowPass lp(n, fs, cutoff);
      const auto y = lp.Apply(x), ref = DirectBrickWall(x, fs, cutoff);
      double scale = 0;
      for (double v : x) scale = std::max(scale, std::fabs(v));
      INFO("n = " << n << ", cutoff = " << cutoff << " Hz, transform size " << lp.transform_size());
      REQUIRE(y.size() == n);
      CHECK(MaxAbsDiff(y, ref) < 1e-12 * scale * std::sqrt(double(n)));
    }
  }
}

TEST_CASE("the low-pass transform size has small factors and covers the linear convolution",
          "[learner][lowpass]") {
  CHECK(gearilc::learner::FastFftSize(40001) == 40960);  // 2^13 x 5, the nominal record
  for (std::size_t n = 1; n < 5000; n += 7) {
    std::size_t m = gearilc::learner::FastFftSize(n), r = m;
    REQUIRE(m >= n);
    REQUIRE(m % 4 == 0);
    for (std::size_t p : {2u, 3u, 5u})
      while (r % p == 0) r /= p;
    REQUIRE(r == 1);
    REQUIRE(m < 2 * n + 8);  // never more than a doubling (a power of two is a candidate)
  }
  // the nominal record at 650 Hz: bin 1300 is 649.97 Hz (kept), bin 1301 is 650.47 Hz
  const LowPass lp(kN, kFs, 650.0);
  CHECK(lp.kept_bins() == 1300);
  CHECK(lp.transform_size() == 40960);
}
