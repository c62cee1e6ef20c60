#pragma once
// Deterministic random numbers that are the same on every platform: SplitMix64 as the
// engine and our own uniform, normal (Box-Muller) and half-normal transforms, because the
// standard library's distributions differ between implementations. A stream is keyed by
// (seed, stream id), so draws depend only on those two numbers.

#include <cmath>
#include <cstdint>

namespace gearilc {

class Random {
 public:
  Random(std::uint64_t seed, std::uint64_t stream) : state_(Mix(seed ^ Mix(stream + 0x9E3779B97F4A7C15ULL))) {}

  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    return Mix(z);
  }
  // uniform on [0, 1) with 53 random bits
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  // uniform on (0, 1]: safe for log
  double UniformOpen() { return (static_cast<double>(Next() >> 11) + 1.0) * 0x1.0p-53; }
  // standard normal by Box-Muller; the second value of each pair is kept for the next call
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(UniformOpen()));
    const double a = 2.0 * 3.141592653589793 * Uniform();
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  // |N(0, 1)|
  double HalfNormal() { return std::fabs(Normal()); }

 private:
  static std::uint64_t Mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace gearilc
