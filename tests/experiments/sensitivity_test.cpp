// The sensitivity designs and estimators against closed forms: the Ishigami function's
// analytic indices (Ishigami and Homma 1990; Sobol' and Levitan 1999), a linear model's
// (S1 = ST = a_i^2 / sum a_j^2 for uniform factors of equal range) and its exact elementary
// effects (a_i times the range, sigma 0); Saltelli's row structure and Morris trajectories
// that move one factor by delta at a time. SALib itself is compared in
// tests/apps/sensitivity_test.py.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/sensitivity.hpp"

using namespace gearilc;

namespace {

constexpr double kPi = 3.141592653589793;

SensitivityDesign Cube(SensitivityMethod m, int d, long n, double lo, double hi) {
  SensitivityDesign s;
  s.method = m;
  for (int i = 0; i < d; ++i) s.params.push_back({"x" + std::to_string(i + 1), lo, hi, false, false});
  s.samples = n;
  return s;
}

std::vector<double> Evaluate(const SensitivityDesign& d, double (*f)(const std::vector<double>&)) {
  std::vector<double> y;
  for (long r = 0; r < d.Rows(); ++r) y.push_back(f(d.Row(r)));
  return y;
}

double IshigamiRow(const std::vector<double>& x) { return Ishigami(x[0], x[1], x[2]); }
double LinearRow(const std::vector<double>& x) { return 1.0 * x[0] + 2.0 * x[1] + 3.0 * x[2]; }

}  // namespace

TEST_CASE("the Ishigami indices at N = 4096 are the analytic ones within their confidence", "[sensitivity]") {
  // a = 7, b = 0.1: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2 / 2,
  // V2 = a^2/8, V13 = b^2 pi^8 (1/18 - 1/50)
  const double a = 7, b = 0.1, p4 = std::pow(kPi, 4), p8 = std::pow(kPi, 8);
  const double V = a * a / 8 + b * p4 / 5 + b * b * p8 / 18 + 0.5, V1 = 0.5 * std::pow(1 + b * p4 / 5, 2),
               V2 = a * a / 8, V13 = b * b * p8 * (1.0 / 18 - 1.0 / 50);
  const double S1[3] = {V1 / V, V2 / V, 0.0}, ST[3] = {(V1 + V13) / V, V2 / V, V13 / V};
  SensitivityDesign d = Cube(SensitivityMethod::kSobol, 3, 4096, -kPi, kPi);
  d.second_order = true;
  const auto y = Evaluate(d, IshigamiRow);
  const OutputIndices o = Analyze(d, "y", y, std::vector<bool>(y.size(), false));
  REQUIRE(o.defined);
  CHECK(o.blocks_used == 4096);
  for (std::size_t j = 0; j < 3; ++j) {
    CHECK(std::fabs(o.sobol.S1[j] - S1[j]) < o.sobol.S1_conf[j]);
    CHECK(std::fabs(o.sobol.ST[j] - ST[j]) < o.sobol.ST_conf[j]);
    CHECK(o.sobol.S1_conf[j] > 0.005);  // a real spread, not a zero that passes everything
  }
  // the only interaction is x1 with x3
  CHECK(std::fabs(o.sobol.S2[0][2] - V13 / V) < o.sobol.S2_conf[0][2]);
  CHECK(std::fabs(o.sobol.S2[0][1]) < o.sobol.S2_conf[0][1]);
  CHECK(std::fabs(o.sobol.S2[1][2]) < o.sobol.S2_conf[1][2]);
  CHECK(o.sobol.S2[2][0] == o.sobol.S2[0][2]);
}

TEST_CASE("the Ishigami indices at N = 4096 first and total are SALib's", "[sensitivity]") {
  // SALib 1.6.0, sobol.analyze(problem, Y, calc_second_order=False) on gearsim's samples.csv of
  // `gearsim sensitivity --model ishigami --method sobol --samples 4096` (2026-12-24); gearsim
  // and SALib sum in different orders, so they agree to about 1e-15
  const double S1[3] = {0.3141064186889406, 0.4424727521202116, -6.487942625889765e-05};
  const double ST[3] = {0.5574345763096968, 0.4424541534958445, 0.24329312192218322};
  const SensitivityDesign d = Cube(SensitivityMethod::kSobol, 3, 4096, -kPi, kPi);
  const auto y = Evaluate(d, IshigamiRow);
  const OutputIndices o = Analyze(d, "y", y, std::vector<bool>(y.size(), false));
  for (std::size_t j = 0; j < 3; ++j) {
    CHECK(std::fabs(o.sobol.S1[j] - S1[j]) < 1e-12);
    CHECK(std::fabs(o.sobol.ST[j] - ST[j]) < 1e-12);
  }
}

TEST_CASE("a linear model's Sobol' indices are a_i^2 / sum a_j^2", "[sensitivity]") {
  const SensitivityDesign d = Cube(SensitivityMethod::kSobol, 3, 2048, 0.0, 1.0);
  const auto y = Evaluate(d, LinearRow);
  const OutputIndices o = Analyze(d, "y", y, std::vector<bool>(y.size(), false));
  const double want[3] = {1.0 / 14, 4.0 / 14, 9.0 / 14};
  for (std::size_t j = 0; j < 3; ++j) {
    CHECK(o.sobol.S1[j] == Approx(want[j]).margin(0.01));
    CHECK(o.sobol.ST[j] == Approx(want[j]).margin(0.01));
  }
}

TEST_CASE("Saltelli's rows: A, AB_j (A with column j from B), BA_j, B", "[sensitivity]") {
  SensitivityDesign d = Cube(SensitivityMethod::kSobol, 3, 8, 10.0, 20.0);
  d.second_order = true;
  REQUIRE(d.RowsPerBlock() == 8);
  REQUIRE(d.Rows() == 64);
  for (long i = 0; i < 8; ++i) {
    const auto A = d.UnitRow(i * 8), B = d.UnitRow(i * 8 + 7);
    for (std::size_t j = 0; j < 3; ++j) {
      const auto AB = d.UnitRow(i * 8 + 1 + static_cast<long>(j)), BA = d.UnitRow(i * 8 + 4 + static_cast<long>(j));
      for (std::size_t c = 0; c < 3; ++c) {
        CHECK(AB[c] == (c == j ? B[c] : A[c]));
        CHECK(BA[c] == (c == j ? A[c] : B[c]));
      }
    }
  }
  // scaled: 10 + 10 u; a log factor: 10 * 2^u
  d.params[1].log = true;
  const auto u = d.UnitRow(13), x = d.Row(13);
  CHECK(x[0] == Approx(10 + 10 * u[0]).epsilon(1e-15));
  CHECK(x[1] == Approx(10 * std::pow(2.0, u[1])).epsilon(1e-14));
}

TEST_CASE("Morris trajectories move one factor by delta per step; a linear model's effects are exact", "[sensitivity]") {
  SensitivityDesign d = Cube(SensitivityMethod::kMorris, 3, 50, -2.0, 2.0);
  d.levels = 6;
  const double delta = 6.0 / 10.0;
  for (long t = 0; t < d.Blocks(); ++t) {
    std::vector<int> moved(3, 0);
    for (long j = 0; j < 3; ++j) {
      const auto a = d.UnitRow(t * 4 + j), b = d.UnitRow(t * 4 + j + 1);
      int changes = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        // on the grid k / (p - 1)
        CHECK(std::fabs(a[c] * 5 - std::round(a[c] * 5)) < 1e-12);
        if (a[c] != b[c]) {
          ++changes;
          ++moved[c];
          CHECK(std::fabs(std::fabs(b[c] - a[c]) - delta) < 1e-12);
        }
      }
      CHECK(changes == 1);
    }
    CHECK(moved == std::vector<int>{1, 1, 1});
  }
  const auto y = Evaluate(d, LinearRow);
  const OutputIndices o = Analyze(d, "y", y, std::vector<bool>(y.size(), false));
  // an elementary effect is a_i times the range (4) per unit step of the cube
  for (std::size_t c = 0; c < 3; ++c) {
    CHECK(o.morris.mu_star[c] == Approx(4.0 * static_cast<double>(c + 1)).epsilon(1e-12));
    CHECK(o.morris.mu[c] == Approx(4.0 * static_cast<double>(c + 1)).epsilon(1e-12));
    CHECK(o.morris.sigma[c] < 1e-12);
  }
  // trajectories depend on the seed alone
  SensitivityDesign e = d;
  e.seed = 2;
  bool differs = false;
  for (long r = 0; r < 40; ++r) differs = differs || e.UnitRow(r) != d.UnitRow(r);
  CHECK(differs);
  SensitivityDesign same = Cube(SensitivityMethod::kMorris, 3, 50, -2.0, 2.0);
  same.levels = 6;
  CHECK(same.UnitRow(5) == d.UnitRow(5));
}

TEST_CASE("a failed row drops its block; a constant output has no Sobol' indices, and says why", "[sensitivity]") {
  const SensitivityDesign d = Cube(SensitivityMethod::kSobol, 3, 256, -kPi, kPi);
  auto y = Evaluate(d, IshigamiRow);
  std::vector<bool> failed(y.size(), false);
  failed[5 * 5 + 2] = true;  // a row of block 5
  y[5 * 5 + 2] = 1e300;      // whatever it holds is not read
  const OutputIndices o = Analyze(d, "y", y, failed);
  REQUIRE(o.defined);
  CHECK(o.blocks_used == 255);
  CHECK(std::fabs(o.sobol.S1[1] - 0.4424) < 0.1);
  const OutputIndices c = Analyze(d, "reengagements", std::vector<double>(y.size(), 3.0), std::vector<bool>(y.size(), false));
  CHECK_FALSE(c.defined);
  CHECK(c.reason.find("constant") != std::string::npos);
  std::vector<bool> all(y.size(), true);
  const OutputIndices n = Analyze(d, "y", y, all);
  CHECK_FALSE(n.defined);
  CHECK(n.reason.find("0 of 256") != std::string::npos);
}

TEST_CASE("bad designs are refused with the reason", "[sensitivity]") {
  SensitivityDesign d = Cube(SensitivityMethod::kSobol, 2, 64, 0.0, 1.0);
  CHECK(d.Problem().empty());
  d.params[0].log = true;
  CHECK(d.Problem().find("MIN > 0") != std::string::npos);
  d = Cube(SensitivityMethod::kSobol, 65, 64, 0.0, 1.0);
  CHECK(d.Problem().find("at most 64") != std::string::npos);
  d = Cube(SensitivityMethod::kMorris, 2, 64, 0.0, 1.0);
  d.params[1].integer = true;
  CHECK(d.Problem().find("integer") != std::string::npos);
  d.params[1].integer = false;
  d.levels = 5;
  CHECK(d.Problem().find("even") != std::string::npos);
  d = Cube(SensitivityMethod::kSobol, 2, 1, 0.0, 1.0);
  CHECK(d.Problem().find("at least 2") != std::string::npos);
  d = Cube(SensitivityMethod::kSobol, 2, 64, 1.0, 1.0);
  CHECK(d.Problem().find("MIN < MAX") != std::string::npos);
}

TEST_CASE("the normal quantile", "[sensitivity]") {
  CHECK(NormalQuantile(0.975) == Approx(1.959963984540054).epsilon(1e-13));
  CHECK(NormalQuantile(0.5) == Approx(0.0).margin(1e-15));
  CHECK(NormalQuantile(0.995) == Approx(2.5758293035489004).epsilon(1e-13));
}
