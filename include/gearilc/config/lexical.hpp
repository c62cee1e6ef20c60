#pragma once
// The shapes of the tokens users type (numbers, integers, key names, key paths), checked by
// one linear scan each: no regular expressions (std::regex recurses per character and
// overflows the stack on a long token), and a bound on every token's length.

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gearilc::config {

// the longest number, key name or key path accepted; longer ones are refused by name before
// they are scanned (a double has 17 significant digits; no key path is near 200 characters)
inline constexpr std::size_t kMaxTokenChars = 1000;

// [-+]? (digits [. digits?] | . digits) ([eE] [-+]? digits)?
inline bool IsDecimalNumber(std::string_view s) {
  std::size_t i = 0, n = s.size();
  if (n == 0 || n > kMaxTokenChars) return false;
  if (s[i] == '+' || s[i] == '-') ++i;
  auto digits = [&]() {
    const std::size_t from = i;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i;
    return i - from;
  };
  const std::size_t whole = digits();
  std::size_t frac = 0;
  if (i < n && s[i] == '.') {
    ++i;
    frac = digits();
  }
  if (whole == 0 && frac == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

// [-+]? digits
inline bool IsInteger(std::string_view s) {
  std::size_t i = 0;
  if (s.empty() || s.size() > kMaxTokenChars) return false;
  if (s[0] == '+' || s[0] == '-') ++i;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

// [A-Za-z_][A-Za-z0-9_]*
inline bool IsKeyName(std::string_view s) {
  if (s.empty() || s.size() > kMaxTokenChars) return false;
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (!alpha(s[0])) return false;
  for (char c : s)
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  return true;
}

// name([digits])?(.name([digits])?)*: contact.half_backlash_um, task.speed_table[2].t_s
inline bool IsKeyPath(std::string_view s) {
  if (s.empty() || s.size() > kMaxTokenChars) return false;
  std::size_t i = 0;
  while (true) {
    const std::size_t from = i;
    while (i < s.size() && s[i] != '.' && s[i] != '[') ++i;
    if (!IsKeyName(s.substr(from, i - from))) return false;
    if (i < s.size() && s[i] == '[') {
      const std::size_t open = ++i;
      while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
      if (i == open || i == s.size() || s[i] != ']') return false;
      ++i;
    }
    if (i == s.size()) return true;
    if (s[i] != '.') return false;
    ++i;
  }
}

// Levenshtein distance, for "did you mean" on a misspelt key, subcommand or flag
inline std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// a token for a message: at most 40 characters, and how long it was when cut
inline std::string Shorten(std::string_view s, std::size_t keep = 40) {
  if (s.size() <= keep) return std::string(s);
  return std::string(s.substr(0, keep)) + "... (" + std::to_string(s.size()) + " characters)";
}

}  // namespace gearilc::config
