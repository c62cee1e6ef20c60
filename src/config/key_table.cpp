// The key vocabulary: unit conversions, ranges and their sentences, key paths.

#include "gearilc/config/key_table.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace gearilc::config {

namespace {
constexpr double kPi = 3.141592653589793;
constexpr double kRpm = 2.0 * kPi / 60.0;
}  // namespace

double ToMember(Conversion c, double v) {
  switch (c) {
    case Conversion::kNone: return v;
    case Conversion::kMilli: return v * 1e-3;
    case Conversion::kMicro: return v * 1e-6;
    case Conversion::kDegree: return v * kPi / 180.0;
    case Conversion::kRpm: return v * kRpm;
    case Conversion::kGiga: return v * 1e9;
  }
  return v;
}

double ToFile(Conversion c, double v) {
  switch (c) {
    case Conversion::kNone: return v;
    case Conversion::kMilli: return v * 1e3;
    case Conversion::kMicro: return v * 1e6;
    case Conversion::kDegree: return v * 180.0 / kPi;
    case Conversion::kRpm: return v / kRpm;
    case Conversion::kGiga: return v * 1e-9;
  }
  return v;
}

const char* MemberUnit(Conversion c) {
  switch (c) {
    case Conversion::kNone: return "";
    case Conversion::kMilli: return "m";
    case Conversion::kMicro: return "m";
    case Conversion::kDegree: return "rad";
    case Conversion::kRpm: return "rad/s";
    case Conversion::kGiga: return "Pa";
  }
  return "";
}

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo = min_open ? v > min : v >= min;
  const bool hi = max_open ? v < max : v <= max;
  return lo && hi;
}

std::string Range::Describe() const {
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    return std::string(buf);
  };
  const bool no_lo = std::isinf(min), no_hi = std::isinf(max);
  if (no_lo && no_hi) return "must be finite";
  if (no_hi) {
    if (min == 0.0 && min_open) return "must be positive";
    return std::string(min_open ? "must exceed " : "must be >= ") + num(min);
  }
  if (no_lo) return std::string(max_open ? "must be below " : "must be <= ") + num(max);
  return "must lie in " + std::string(min_open ? "(" : "[") + num(min) + ", " + num(max) + (max_open ? ")" : "]");
}

std::string KeySpec::Name() const {
  const auto dot = path.find_last_of('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string KeySpec::FieldName() const {
  const auto list = path.rfind("[].");
  return list == std::string::npos ? Name() : path.substr(list + 3);
}

// a range failure's sentence, for the side that failed: "b_half must be >= 0", or past a
// sanity bound "b_half must be <= 10000 (a sanity bound: ...)"
std::string RangeMessage(const KeySpec& key, double v) {
  config::Range r = key.range;
  std::string note = key.range_note;
  if (!key.sanity_note.empty() || !key.sanity_note_low.empty()) {
    // name the side that failed, with its reason
    const bool above = r.max_open ? v >= r.max : v > r.max;
    if (above) {
      r.min = -std::numeric_limits<double>::infinity();
      if (!key.sanity_note.empty()) note = key.sanity_note;
    } else {
      r.max = std::numeric_limits<double>::infinity();
      // zero or negative for a positive quantity: say so; a small positive value: the sanity bound
      if (!key.sanity_note_low.empty() && r.min > 0.0 && v <= 0.0) {
        r.min = 0.0;
        r.min_open = true;
      } else if (!key.sanity_note_low.empty()) {
        note = key.sanity_note_low;
      }
    }
  }
  std::string m = r.Describe();
  if (!key.symbol.empty()) m = key.symbol + " " + m;
  if (!note.empty()) m += " (" + note + ")";
  return m;
}

std::optional<std::string> RangeProblem(const KeySpec& key, double file_value) {
  if (!key.Ranged() || key.range.Contains(file_value)) return std::nullopt;
  return RangeMessage(key, file_value);
}

std::optional<KeyPath> ParseKeyPath(std::string_view path) {
  KeyPath p;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] != '[') {
      p.table_path += path[i];
      continue;
    }
    const auto close = path.find(']', i);
    if (close == std::string_view::npos) return std::nullopt;
    const std::string digits(path.substr(i + 1, close - i - 1));
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    p.indices.push_back(static_cast<std::size_t>(std::strtoul(digits.c_str(), nullptr, 10)));
    p.table_path += "[]";
    i = close;
  }
  return p;
}

}  // namespace gearilc::config
