#pragma once
// Sobol' low-discrepancy points in [0, 1)^d, unscrambled, in Gray-code order, from the
// direction numbers of Joe and Kuo (2008, "new-joe-kuo-6.21201", the table scipy.stats.qmc
// uses): point n of dimension j is the XOR of the direction numbers v_j,k over the bits k
// of gray(n) = n ^ (n >> 1), at 30 bits, so point n is computed on its own (a shard or a
// resumed run never walks the sequence from its start) and equals
// scipy.stats.qmc.Sobol(d, scramble=False).random(n + 1)[n] exactly.

#include <cstdint>
#include <vector>

namespace gearilc {

class SobolSequence {
 public:
  static constexpr int kMaxDimensions = 128;  // the table's dimensions
  static constexpr int kBits = 30;            // points are multiples of 2^-30
  static constexpr long kMaxPoints = 1L << kBits;

  // dimensions: 1..kMaxDimensions (std::invalid_argument otherwise)
  explicit SobolSequence(int dimensions);
  int dimensions() const { return static_cast<int>(v_.size()); }
  // point n (0 <= n < kMaxPoints; point 0 is the origin)
  std::vector<double> Point(long n) const;

 private:
  std::vector<std::vector<std::uint32_t>> v_;  // per dimension, kBits direction numbers
};

}  // namespace gearilc
