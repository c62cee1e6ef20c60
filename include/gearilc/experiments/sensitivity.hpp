#pragma once
// Global sensitivity: the designs and the estimators SALib publishes, so that SALib's
// `analyze` read on gearsim's samples gives gearsim's indices.
//   - Sobol' (variance-based): Saltelli's design on an unscrambled Sobol' sequence of 2D
//     dimensions, each base sample i a block of rows A, AB_1..AB_D, (BA_1..BA_D), B (SALib's
//     order); first-order S1 and total ST by Saltelli et al. (2010) and Jansen, second-order
//     S2 by Saltelli (2002), all normalised by the sample variance of A and B.
//   - Morris (elementary effects): trajectories of D + 1 rows on a grid of p levels, step
//     delta = p / (2 (p - 1)), as in Morris (1991) and SALib's sampler; mu, mu*, sigma.
// Confidence half-widths are bootstrap ones (resamples of the blocks or trajectories,
// z quantile times the standard deviation, ddof 1), drawn from our own Random so they are
// the same on every machine; they are SALib's estimator but not its random draws.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gearilc {

enum class SensitivityMethod { kSobol, kMorris };
const char* SensitivityMethodName(SensitivityMethod m);

// one factor: a key path and its range, uniform in the value or (log) in its logarithm
struct SensitivityParam {
  std::string key;
  double min = 0.0, max = 1.0;
  bool log = false;
  bool integer = false;  // an integer key: the value is rounded to the nearest whole number
  double FromUnit(double u) const;  // u in [0, 1] to the key's value
};

struct SensitivityDesign {
  SensitivityMethod method = SensitivityMethod::kSobol;
  std::vector<SensitivityParam> params;
  long samples = 0;           // Sobol': N base samples (a power of 2 is best); Morris: trajectories
  bool second_order = false;  // Sobol': also the BA rows and S2
  int levels = 4;             // Morris: grid levels p (even)
  std::uint64_t seed = 1;     // Morris trajectories and the bootstrap resamples
  int resamples = 100;        // bootstrap resamples for the confidence half-widths (SALib's default)
  double conf_level = 0.95;   // their confidence level (SALib's default)

  int D() const { return static_cast<int>(params.size()); }
  long RowsPerBlock() const;  // Sobol': D + 2 or 2D + 2; Morris: D + 1
  long Blocks() const { return samples; }
  long Rows() const { return samples * RowsPerBlock(); }
  // what is wrong with the design ("" when nothing is)
  std::string Problem() const;
  // row r in the unit cube, and in the keys' values
  std::vector<double> UnitRow(long r) const;
  std::vector<double> Row(long r) const;
};

struct SobolIndices {
  std::vector<double> S1, S1_conf, ST, ST_conf;      // per factor
  std::vector<std::vector<double>> S2, S2_conf;      // D x D, symmetric, the diagonal 0 (second order)
};
struct MorrisIndices {
  std::vector<double> mu, mu_star, mu_star_conf, sigma;  // per factor
};

// one output's indices; defined false (with the reason) when they cannot be estimated
struct OutputIndices {
  std::string metric;
  bool defined = true;
  std::string reason;
  long blocks_used = 0;  // base samples or trajectories whose every row ran
  SobolIndices sobol;
  MorrisIndices morris;
};

// the indices of one output over the design's rows; failed[r]: row r has no value (its
// block is left out of the estimators). Undefined (not thrown) when the output is constant
// over the rows used, or fewer than 2 blocks are complete.
OutputIndices Analyze(const SensitivityDesign& design, const std::string& metric, std::span<const double> y,
                      const std::vector<bool>& failed);

// the standard normal quantile (for the confidence half-widths)
double NormalQuantile(double p);

// the Ishigami function (Ishigami and Homma 1990), a built-in test model with known indices:
// sin x1 + a sin^2 x2 + b x3^4 sin x1 on [-pi, pi]^3
double Ishigami(double x1, double x2, double x3, double a = 7.0, double b = 0.1);

}  // namespace gearilc
