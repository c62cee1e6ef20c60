#include "gearilc/experiments/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "gearilc/experiments/random.hpp"
#include "gearilc/experiments/sobol_sequence.hpp"

namespace gearilc {

namespace {

// the Random streams: one per Morris trajectory (stream = trajectory), the bootstrap's apart
constexpr std::uint64_t kBootstrapStream = 0xB0075747ULL << 32;
constexpr long kMaxRows = 100000000;  // 1e8 rows: far beyond any study that can be simulated

double MorrisDelta(int levels) { return levels / (2.0 * (levels - 1)); }

double MeanOf(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// the sample standard deviation (ddof 1)
double StdDdof1(const std::vector<double>& v) {
  const double m = MeanOf(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// the Sobol' blocks of one output, each row normalised as SALib does ((y - mean) / std)
struct Blocks {
  std::vector<double> A, B;
  std::vector<std::vector<double>> AB, BA;  // per factor
};

// a resample of the blocks: the block indices it takes (nullptr: every block once, in order)
using View = const std::vector<long>*;
inline std::size_t Count(const Blocks& b, View v) { return v ? v->size() : b.A.size(); }
inline std::size_t At(View v, std::size_t i) { return v ? static_cast<std::size_t>((*v)[i]) : i; }

// the variance (ddof 0) of A and B together; 0 when their range is below machine epsilon
// (SALib's guard: its estimators are 0 then)
double VarAB(const Blocks& b, View v) {
  const std::size_t n = Count(b, v);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, s = 0.0;
  // A then B, as SALib concatenates them
  for (const auto* col : {&b.A, &b.B})
    for (std::size_t i = 0; i < n; ++i) {
      const double x = (*col)[At(v, i)];
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      s += x;
    }
  if (hi - lo <= std::numeric_limits<double>::epsilon()) return 0.0;
  const double m = s / static_cast<double>(2 * n);
  double q = 0.0;
  for (const auto* col : {&b.A, &b.B})
    for (std::size_t i = 0; i < n; ++i) q += ((*col)[At(v, i)] - m) * ((*col)[At(v, i)] - m);
  const double var = q / static_cast<double>(2 * n);
  return var > std::numeric_limits<double>::epsilon() ? var : 0.0;
}

double FirstOrder(const Blocks& b, std::size_t j, double var, View v) {
  if (var == 0.0) return 0.0;
  const std::size_t n = Count(b, v);
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = At(v, i);
    s += b.B[k] * (b.AB[j][k] - b.A[k]);
  }
  return s / static_cast<double>(n) / var;
}

double TotalOrder(const Blocks& b, std::size_t j, double var, View v) {
  if (var == 0.0) return 0.0;
  const std::size_t n = Count(b, v);
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = At(v, i);
    s += (b.A[k] - b.AB[j][k]) * (b.A[k] - b.AB[j][k]);
  }
  return 0.5 * s / static_cast<double>(n) / var;
}

double SecondOrder(const Blocks& b, std::size_t j, std::size_t c, double var, View v) {
  if (var == 0.0) return 0.0;
  const std::size_t n = Count(b, v);
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = At(v, i);
    s += b.BA[j][k] * b.AB[c][k] - b.A[k] * b.B[k];
  }
  return s / static_cast<double>(n) / var - FirstOrder(b, j, var, v) - FirstOrder(b, c, var, v);
}

// one resample of n indices drawn with replacement, the next from the stream
void Draw(Random* rng, long n, std::vector<long>* out) {
  out->resize(static_cast<std::size_t>(n));
  for (auto& i : *out) i = static_cast<long>(rng->Next() % static_cast<std::uint64_t>(n));
}

// the blocks whose every row ran
std::vector<long> CompleteBlocks(const SensitivityDesign& d, const std::vector<bool>& failed) {
  std::vector<long> out;
  const long step = d.RowsPerBlock();
  for (long i = 0; i < d.Blocks(); ++i) {
    bool ok = true;
    for (long r = i * step; r < (i + 1) * step; ++r) ok = ok && !(r < static_cast<long>(failed.size()) && failed[static_cast<std::size_t>(r)]);
    if (ok) out.push_back(i);
  }
  return out;
}

void AnalyzeSobol(const SensitivityDesign& d, std::span<const double> y, const std::vector<long>& used, OutputIndices* out) {
  const std::size_t D = static_cast<std::size_t>(d.D());
  const long step = d.RowsPerBlock();
  // normalise over the rows used, as SALib does before it separates the blocks
  double s = 0.0;
  long n = 0;
  for (long i : used)
    for (long r = i * step; r < (i + 1) * step; ++r, ++n) s += y[static_cast<std::size_t>(r)];
  const double mean = s / static_cast<double>(n);
  double q = 0.0;
  for (long i : used)
    for (long r = i * step; r < (i + 1) * step; ++r) q += (y[static_cast<std::size_t>(r)] - mean) * (y[static_cast<std::size_t>(r)] - mean);
  const double sd = std::sqrt(q / static_cast<double>(n));
  auto at = [&](long r) { return (y[static_cast<std::size_t>(r)] - mean) / sd; };
  Blocks all;
  all.AB.assign(D, {});
  if (d.second_order) all.BA.assign(D, {});
  for (long i : used) {
    const long r0 = i * step;
    all.A.push_back(at(r0));
    all.B.push_back(at(r0 + step - 1));
    for (std::size_t j = 0; j < D; ++j) {
      all.AB[j].push_back(at(r0 + 1 + static_cast<long>(j)));
      if (d.second_order) all.BA[j].push_back(at(r0 + 1 + static_cast<long>(D + j)));
    }
  }
  const long N = static_cast<long>(used.size());
  const double var = VarAB(all, nullptr);
  const double z = NormalQuantile(0.5 + d.conf_level / 2.0);
  // the resamples one at a time, each estimator's values kept (memory: N indices and R
  // values per estimator, not R copies of the blocks)
  const std::size_t R = static_cast<std::size_t>(d.resamples);
  std::vector<std::vector<double>> e1(D, std::vector<double>(R)), eT(D, std::vector<double>(R));
  std::vector<std::vector<std::vector<double>>> e2;
  if (d.second_order) e2.assign(D, std::vector<std::vector<double>>(D, std::vector<double>(R)));
  bool varies = false;
  Random rng(d.seed, kBootstrapStream);
  std::vector<long> idx;
  for (std::size_t r = 0; r < R; ++r) {
    Draw(&rng, N, &idx);
    const double v = VarAB(all, &idx);
    varies = varies || v != 0.0;
    for (std::size_t j = 0; j < D; ++j) {
      e1[j][r] = FirstOrder(all, j, v, &idx);
      eT[j][r] = TotalOrder(all, j, v, &idx);
      if (d.second_order)
        for (std::size_t k = j + 1; k < D; ++k) e2[j][k][r] = SecondOrder(all, j, k, v, &idx);
    }
  }
  auto conf = [&](const std::vector<double>& e) { return varies ? z * StdDdof1(e) : 0.0; };
  auto& S = out->sobol;
  for (std::size_t j = 0; j < D; ++j) {
    S.S1.push_back(FirstOrder(all, j, var, nullptr));
    S.S1_conf.push_back(conf(e1[j]));
    S.ST.push_back(TotalOrder(all, j, var, nullptr));
    S.ST_conf.push_back(conf(eT[j]));
  }
  if (d.second_order) {
    S.S2.assign(D, std::vector<double>(D, 0.0));
    S.S2_conf.assign(D, std::vector<double>(D, 0.0));
    for (std::size_t j = 0; j < D; ++j)
      for (std::size_t k = j + 1; k < D; ++k) {
        S.S2[j][k] = S.S2[k][j] = SecondOrder(all, j, k, var, nullptr);
        S.S2_conf[j][k] = S.S2_conf[k][j] = conf(e2[j][k]);
      }
  }
}

void AnalyzeMorris(const SensitivityDesign& d, std::span<const double> y, const std::vector<long>& used, OutputIndices* out) {
  const std::size_t D = static_cast<std::size_t>(d.D());
  const long step = d.RowsPerBlock();
  const double delta = MorrisDelta(d.levels);
  // ee[c][t]: the elementary effect of factor c on trajectory t
  std::vector<std::vector<double>> ee(D);
  for (long t : used) {
    for (long j = 0; j + 1 < step; ++j) {
      const long r0 = t * step + j;
      const auto u0 = d.UnitRow(r0), u1 = d.UnitRow(r0 + 1);
      for (std::size_t c = 0; c < D; ++c)
        if (u1[c] != u0[c]) {
          const double dy = y[static_cast<std::size_t>(r0 + 1)] - y[static_cast<std::size_t>(r0)];
          ee[c].push_back((u1[c] > u0[c] ? dy : -dy) / delta);
        }
    }
  }
  const long T = static_cast<long>(used.size());
  const double z = NormalQuantile(0.5 + d.conf_level / 2.0);
  auto& M = out->morris;
  std::vector<std::vector<double>> abs_ee(D), star(D);  // |ee|, and mu* of each resample
  for (std::size_t c = 0; c < D; ++c) {
    const auto& e = ee[c];
    for (double x : e) abs_ee[c].push_back(std::fabs(x));
    M.mu.push_back(MeanOf(e));
    M.mu_star.push_back(MeanOf(abs_ee[c]));
    M.sigma.push_back(StdDdof1(e));
  }
  // the resamples one at a time, as for Sobol'
  Random rng(d.seed, kBootstrapStream);
  std::vector<long> idx;
  for (int r = 0; r < d.resamples; ++r) {
    Draw(&rng, T, &idx);
    for (std::size_t c = 0; c < D; ++c) {
      double s = 0.0;
      for (long i : idx) s += abs_ee[c][static_cast<std::size_t>(i)];
      star[c].push_back(s / static_cast<double>(idx.size()));
    }
  }
  for (std::size_t c = 0; c < D; ++c) M.mu_star_conf.push_back(z * StdDdof1(star[c]));
}

}  // namespace

const char* SensitivityMethodName(SensitivityMethod m) { return m == SensitivityMethod::kSobol ? "sobol" : "morris"; }

double SensitivityParam::FromUnit(double u) const {
  double v;
  if (u <= 0.0) v = min;
  else if (u >= 1.0) v = max;
  else v = log ? std::exp(std::log(min) + u * (std::log(max) - std::log(min))) : min + u * (max - min);
  return integer ? std::round(v) : v;
}

long SensitivityDesign::RowsPerBlock() const {
  if (method == SensitivityMethod::kMorris) return D() + 1;
  return second_order ? 2L * D() + 2 : D() + 2;
}

std::string SensitivityDesign::Problem() const {
  if (params.empty()) return "no factors (give at least one --param)";
  const int max_d = method == SensitivityMethod::kSobol ? SobolSequence::kMaxDimensions / 2 : 1000;
  if (D() > max_d)
    return std::to_string(D()) + " factors: at most " + std::to_string(max_d) +
           (method == SensitivityMethod::kSobol ? " (the Sobol' table has 128 dimensions, two per factor)" : "");
  for (const auto& p : params) {
    if (!(std::isfinite(p.min) && std::isfinite(p.max) && p.min < p.max))
      return p.key + ": the range needs MIN < MAX (finite)";
    if (p.log && !(p.min > 0)) return p.key + ": a log range needs MIN > 0";
    if (p.integer && method == SensitivityMethod::kMorris)
      return p.key + ": an integer key cannot be a Morris factor (a rounded step can vanish, leaving no elementary effect)";
  }
  if (samples < 2) return "--samples must be at least 2";
  if (method == SensitivityMethod::kSobol && samples > SobolSequence::kMaxPoints) return "--samples must be at most 2^30";
  if (samples > kMaxRows / RowsPerBlock())
    return std::to_string(samples) + " samples make more than 1e8 rows";
  if (method == SensitivityMethod::kMorris && (levels < 2 || levels % 2 != 0 || levels > 1000))
    return "--levels must be an even number in 2..1000";
  if (resamples < 2 || resamples > 100000) return "--resamples must be in 2..100000";
  if (!(conf_level > 0.0 && conf_level < 1.0)) return "--conf-level must be inside (0, 1)";
  return "";
}

std::vector<double> SensitivityDesign::UnitRow(long r) const {
  const std::size_t n = params.size();
  const long step = RowsPerBlock(), block = r / step, j = r % step;
  std::vector<double> u(n);
  if (method == SensitivityMethod::kSobol) {
    // A = the base point's first D coordinates, B its last D
    const auto base = SobolSequence(2 * D()).Point(block);
    const bool from_b = j == step - 1 || (second_order && j > D());
    for (std::size_t c = 0; c < n; ++c) u[c] = base[from_b ? c + n : c];
    if (j >= 1 && j <= D()) u[static_cast<std::size_t>(j - 1)] = base[static_cast<std::size_t>(j - 1) + n];  // AB_j
    else if (second_order && j > D() && j < step - 1) u[static_cast<std::size_t>(j - 1 - D())] = base[static_cast<std::size_t>(j - 1 - D())];  // BA_j
    return u;
  }
  // Morris: x* on the lower levels, a random direction per factor and a random order
  Random rng(seed, static_cast<std::uint64_t>(block));
  const double delta = MorrisDelta(levels);
  const int half = levels / 2;
  std::vector<double> x(n);
  std::vector<int> sign(n);
  std::vector<std::size_t> order(n);
  for (std::size_t c = 0; c < n; ++c) {
    const auto k = static_cast<int>(rng.Next() % static_cast<std::uint64_t>(half));
    x[c] = half == 1 ? 0.0 : k * (1.0 - delta) / (half - 1);
  }
  for (std::size_t c = 0; c < n; ++c) sign[c] = (rng.Next() >> 63) ? 1 : -1;
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t c = n; c-- > 1;) std::swap(order[c], order[static_cast<std::size_t>(rng.Next() % (c + 1))]);
  // the factor moved at step c + 1 is order[c]; before its step it sits at x (up) or x + delta (down)
  for (std::size_t c = 0; c < n; ++c) {
    const bool moved = static_cast<long>(c) < j;
    const bool high = sign[c] > 0 ? moved : !moved;
    u[order[c]] = x[c] + (high ? delta : 0.0);
  }
  return u;
}

std::vector<double> SensitivityDesign::Row(long r) const {
  auto u = UnitRow(r);
  for (std::size_t c = 0; c < u.size(); ++c) u[c] = params[c].FromUnit(u[c]);
  return u;
}

OutputIndices Analyze(const SensitivityDesign& d, const std::string& metric, std::span<const double> y,
                      const std::vector<bool>& failed) {
  OutputIndices out;
  out.metric = metric;
  const std::vector<long> used = CompleteBlocks(d, failed);
  out.blocks_used = static_cast<long>(used.size());
  if (used.size() < 2) {
    out.defined = false;
    out.reason = std::to_string(used.size()) + " of " + std::to_string(d.Blocks()) +
                 (d.method == SensitivityMethod::kSobol ? " base samples" : " trajectories") +
                 " ran in every row (at least 2 are needed)";
    return out;
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, big = 0.0;
  for (long i : used)
    for (long r = i * d.RowsPerBlock(); r < (i + 1) * d.RowsPerBlock(); ++r) {
      const double v = y[static_cast<std::size_t>(r)];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      big = std::max(big, std::fabs(v));
    }
  if (d.method == SensitivityMethod::kSobol && !(hi - lo > 1e-12 * big)) {
    out.defined = false;
    out.reason = "constant over the samples (no variance to apportion)";
    return out;
  }
  if (d.method == SensitivityMethod::kSobol) AnalyzeSobol(d, y, used, &out);
  else AnalyzeMorris(d, y, used, &out);
  return out;
}

double NormalQuantile(double p) {
  // bisection on Phi(z) = erfc(-z / sqrt 2) / 2: to the last bit in 200 halvings
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double Ishigami(double x1, double x2, double x3, double a, double b) {
  const double s2 = std::sin(x2);
  return std::sin(x1) + a * s2 * s2 + b * x3 * x3 * x3 * x3 * std::sin(x1);
}

}  // namespace gearilc
