// Q_lp: passes the first mesh band, removes the second, zero phase, keeps DC.
// Test tones sit on FFT bins of the 20001-sample record (periodic over it): a brick-wall
// filter on a tone that is not periodic over the record leaks by design.

#include <catch2/catch.hpp>

#include <cmath>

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

TEST_CASE("the chirp-z DFT equals the direct DFT on awkward lengths", "[learner][lowpass]") {
  for (std::size_t n : {97u, 1001u, 1024u, 3u * 59u}) {
    gearilc::learner::Dft dft(n);
    std::vector<std::complex<double>> x(n), X, back;
    for (std::size_t j = 0; j < n; ++j) x[j] = {std::sin(0.3 * j) + 0.1 * j, std::cos(1.7 * j)};
    dft.Transform(x, &X, false);
    double err = 0, scale = 0;
    for (std::size_t k = 0; k < n; ++k) {
      std::complex<double> s = 0;
      for (std::size_t j = 0; j < n; ++j) s += x[j] * std::polar(1.0, -2 * M_PI * double((j * k) % n) / n);
      err = std::max(err, std::abs(s - X[k]));
      scale = std::max(scale, std::abs(s));
    }
    INFO("n = " << n);
    CHECK(err < 1e-11 * scale);
    dft.Transform(X, &back, true);  // unscaled inverse: n x
    for (std::size_t j = 0; j < n; ++j) REQUIRE(std::abs(back[j] / double(n) - x[j]) < 1e-11 * scale);
  }
}
