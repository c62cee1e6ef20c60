// The reader of key-table documents: shape, values, positions, overrides (reader.hpp).

#include "gearilc/config/reader.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <sstream>

#include "gearilc/config/lexical.hpp"

namespace gearilc::config {

namespace {

// a node as a message may quote it: one line, at most 60 characters
std::string Describe(const YAML::Node& n) {
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a sequence";
  if (n.IsNull()) return "nothing";
  std::string v;
  for (char ch : n.Scalar()) {
    if (ch == '\n') v += "\\n";
    else if (static_cast<unsigned char>(ch) < 0x20) v += '?';
    else v += ch;
  }
  if (v.size() > 60) v = v.substr(0, 57) + "...";
  return "'" + v + "'";
}

std::string Join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

// a deprecated spelling warns once per process
void WarnDeprecated(const std::string& where, const std::string& old_path, const std::string& new_path) {
  static std::mutex mu;
  static std::set<std::string> warned;
  std::lock_guard<std::mutex> lock(mu);
  if (!warned.insert(old_path).second) return;
  std::cerr << "gearsim: warning: " << where << ": " << old_path << " is deprecated; write " << new_path
            << " (it means the same)\n";
}

// pass 2: one value of a key, checked for its kind and syntax (its range comes after)
using FailFn = std::function<void(const std::string&)>;

double ReadNumber(const YAML::Node& n, bool plain, const FailFn& fail) {
  if (!n.IsScalar()) fail("expected a number, got " + Describe(n));
  if (!plain) fail("expected a number, got the string " + Describe(n) + " (quoted or tagged)");
  if (n.Scalar().size() > kMaxTokenChars)
    fail("expected a number, got " + std::to_string(n.Scalar().size()) + " characters (" + Describe(n) +
         "; a number has at most " + std::to_string(kMaxTokenChars) + ")");
  if (!IsDecimalNumber(n.Scalar())) fail("expected a number, got " + Describe(n));
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::BadConversion&) {
    fail("must be finite: " + Describe(n) + " is beyond the range of a double");
  }
  if (!std::isfinite(v)) fail("must be finite (got " + Describe(n) + ")");
  return v;
}

std::int64_t ReadInteger(const YAML::Node& n, bool plain, const FailFn& fail) {
  if (!n.IsScalar()) fail("expected an integer, got " + Describe(n));
  if (!plain) fail("expected an integer, got the string " + Describe(n) + " (quoted or tagged)");
  const std::string& s = n.Scalar();
  if (!IsInteger(s)) fail("expected an integer, got " + Describe(n));
  const std::size_t digits = s.find_first_not_of("+-");
  if (s.size() - digits > 1 && s[digits] == '0')
    fail("expected a decimal integer, got " + Describe(n) + " (a leading zero would read as octal)");
  std::int64_t v = 0;
  const char* first = s.data() + (s[0] == '+' ? 1 : 0);
  const auto r = std::from_chars(first, s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) fail("the integer " + Describe(n) + " is out of range");
  return v;
}

double AsNumber(const Value& v) {
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (auto b = std::get_if<bool>(&v)) return *b ? 1.0 : 0.0;
  return 0.0;
}

// yaml-cpp 0.7 can loop allocating forever on some malformed input (a stray ',' at the
// start of a line, an unclosed '[:'; yaml-cpp issues 499 and 1040): the parse runs under
// an address-space bound 2 GiB above what the process holds, so such input costs a
// bad_alloc, not the machine. Sanitizer builds reserve huge address ranges: no bound there.
class ParseMemoryBound {
 public:
  ParseMemoryBound() {
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
    long pages = 0;
    if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
      std::fclose(f);
    }
    if (pages <= 0 || ::getrlimit(RLIMIT_AS, &old_) != 0) return;
    const rlim_t bound = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (rlim_t{2} << 30);
    if (old_.rlim_cur != RLIM_INFINITY && old_.rlim_cur <= bound) return;
    rlimit r = old_;
    r.rlim_cur = bound;
    active_ = ::setrlimit(RLIMIT_AS, &r) == 0;
#endif
  }
  ~ParseMemoryBound() {
    if (active_) ::setrlimit(RLIMIT_AS, &old_);
  }
  ParseMemoryBound(const ParseMemoryBound&) = delete;
  ParseMemoryBound& operator=(const ParseMemoryBound&) = delete;

 private:
  rlimit old_{};
  bool active_ = false;
};

std::vector<YAML::Node> ParseYaml(const std::string& text, const std::string& source) {
  try {
    const ParseMemoryBound bound;
    return YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream os;
    os << source << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": (syntax): " << e.msg;
    throw ConfigError(os.str());
  } catch (const std::bad_alloc&) {
    throw ConfigError(source + ": (syntax): the YAML parser ran away on this text (a known fault of "
                               "yaml-cpp on malformed YAML, often a stray ',' or an unclosed '[' or '{')");
  }
}

}  // namespace

// the shape

void Shape::AddPath(const std::string& path, const KeySpec* key) {
  keys_[path] = key;
  std::string p = path;
  while (true) {
    const auto dot = p.find_last_of('.');
    const std::string parent = dot == std::string::npos ? "" : p.substr(0, dot);
    children_[parent].insert(dot == std::string::npos ? p : p.substr(dot + 1));
    if (parent.empty()) break;
    sections_.insert(parent);
    p = parent;
  }
}

void Shape::Add(const KeySpec& key) {
  AddPath(key.path, &key);
  for (const auto& a : key.aliases) AddPath(a, &key);
}

// a list element is a section of its own, "stiffness.harmonics[]" (Scan walks into it from
// its list): its fields are keys, and the names "did you mean" offers there
void Shape::AddField(const KeySpec& list, const KeySpec& field) {
  keys_[field.path] = &field;
  // a field inside a mapping of the element ("planets.count"): the mapping is a section
  std::string section = list.path + "[]";
  const std::string name = field.FieldName();
  std::size_t start = 0;
  for (auto dot = name.find('.'); dot != std::string::npos; start = dot + 1, dot = name.find('.', start)) {
    children_[section].insert(name.substr(start, dot - start));
    section += "." + name.substr(start, dot - start);
    sections_.insert(section);
  }
  children_[section].insert(name.substr(start));
}

const KeySpec* Shape::KeyAt(const std::string& table_path) const {
  const auto it = keys_.find(table_path);
  return it == keys_.end() ? nullptr : it->second;
}

bool Shape::IsSection(const std::string& table_path) const { return sections_.count(table_path) > 0; }

std::vector<std::string> Shape::NamesIn(const std::string& section) const {
  const auto it = children_.find(section);
  return it == children_.end() ? std::vector<std::string>{} : std::vector<std::string>(it->second.begin(), it->second.end());
}

// the nearest name known at a level: a few edits, or a quarter of a long name (a dropped
// unit suffix); empty when none is near
std::string Shape::NearestName(const std::string& section, const std::string& name) const {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 4) + 1;
  auto known = children_.find(section);
  if (known == children_.end()) return best;
  for (const auto& n : known->second) {
    const auto d = EditDistance(name, n);
    if (d < best_d) best_d = d, best = n;
  }
  if (!best.empty() || name.size() < 4) return best;
  // a key's leading word typed without its unit suffix ("dampng" for damping_N_s_per_m):
  // one edit from the start of exactly one key
  std::string only;
  int found = 0;
  for (const auto& n : known->second)
    for (std::size_t len = name.size() - 1; len <= name.size() + 1; ++len)
      if (len <= n.size() && EditDistance(name, n.substr(0, len)) <= 1) {
        if (only != n) ++found;
        only = n;
        break;
      }
  return found == 1 ? only : best;
}

// the reading

Reading::Reading(std::string file) : file_(std::move(file)), located_(file_ != "(dict)") {}

void Reading::Fail(const Origin& at, const std::string& key_path, const std::string& msg) const {
  const std::string key = Shown(key_path);
  std::ostringstream os;
  if (!at.assignment.empty()) {
    // the key, when it is not the one assigned (a field inside an assigned list)
    const std::string assigned = at.assignment.substr(0, at.assignment.find('='));
    os << "--set " << Shorten(at.assignment, 80) << ": " << (key == assigned || key.empty() ? "" : key + ": ") << msg;
  } else if (at.mark.is_null() || !located_) {
    os << file_ << ": " << key << ": " << msg;  // no position to show
  } else {
    os << file_ << ":" << at.mark.line + 1 << ":" << at.mark.column + 1 << ": " << key << ": " << msg;
  }
  throw ConfigError(os.str());
}

void Reading::Fail(const Invalid& bad, const std::function<std::optional<double>(const std::string&)>& took) const {
  for (std::string key = bad.key; !key.empty();) {
    auto it = origins_.find(key);
    if (it != origins_.end()) {
      if (key == bad.key || !it->second.assignment.empty()) Fail(it->second, bad.key, bad.message);
      break;  // only a section of it was read
    }
    const auto cut = key.find_last_of(".[");
    key = cut == std::string::npos ? "" : key.substr(0, cut);
  }
  std::string value;
  if (auto v = took ? took(bad.key) : std::nullopt) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.10g", *v);
    value = " (not in the file; it took " + std::string(buf) + ")";
  }
  Fail(Origin{}, bad.key + value, bad.message);
}

const Origin& Reading::OriginOf(const std::string& path) const {
  static const Origin none;
  auto it = origins_.find(path);
  return it == origins_.end() ? none : it->second;
}

std::string Reading::Where(const Origin& o) const {
  if (!o.assignment.empty()) return "--set " + Shorten(o.assignment, 80);
  if (o.mark.is_null()) return file_;
  return file_ + ":" + std::to_string(o.mark.line + 1) + ":" + std::to_string(o.mark.column + 1);
}

// pass 1, a key the table knows: its value under the canonical path (aliases resolved);
// a list's elements are scanned as sections of their own
void Reading::ScanKey(const KeySpec& key, const std::string& table_child, const std::string& child,
                      const Origin& key_origin, const Origin& value_origin, const YAML::Node& value, const Shape& shape,
                      const std::map<std::string, std::string>& assigned) {
  std::string canonical = child;
  if (table_child != key.path) {
    canonical = key.path;
    WarnDeprecated(Where(key_origin), table_child, key.path);
  }
  if (values.count(canonical))
    Fail(key_origin, child, "given twice (also as " + canonical + " or its old spelling)");
  Remember(canonical, value_origin);
  values[canonical] = value;
  if (key.kind != Kind::kList) return;
  if (!value.IsSequence()) Fail(value_origin, canonical, "expected a sequence, got " + Describe(value));
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string element = canonical + "[" + std::to_string(i) + "]";
    Remember(element, Origin{value[i].Mark(), value_origin.assignment});
    sections.insert(element);
    Scan(shape, value[i], key.path + "[]", element, value_origin.assignment, assigned);
  }
}

// pass 1: the document's shape. section: the table path of this mapping; path: its real path
void Reading::Scan(const Shape& shape, const YAML::Node& node, const std::string& section, const std::string& path,
                   const std::string& assignment, const std::map<std::string, std::string>& assigned) {
  if (!node.IsMap())
    Fail(Origin{node.Mark(), assignment}, path.empty() ? "(top level)" : path,
              "expected a mapping, got " + Describe(node));
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      Fail(Origin{kv.first.Mark(), assignment}, path.empty() ? "(top level)" : path,
                "a key must be a plain word, got " + Describe(kv.first));
    const std::string name = kv.first.Scalar();
    if (!IsKeyName(name))
      Fail(Origin{kv.first.Mark(), assignment}, path.empty() ? "(top level)" : path,
                Describe(kv.first) + " is not a key (a key is letters, digits and _)");
    const std::string child = Join(path, name), table_child = Join(section, name);
    auto a = assigned.find(child);
    const std::string why = a != assigned.end() ? a->second : assignment;
    const Origin key_origin{kv.first.Mark(), why}, value_origin{kv.second.Mark(), why};
    if (auto s = seen.find(name); s != seen.end())
      Fail(key_origin, child, "given twice (first at line " + std::to_string(s->second.line + 1) + ")");
    seen[name] = kv.first.Mark();
    if (const KeySpec* k = shape.KeyAt(table_child)) {
      ScanKey(*k, table_child, child, key_origin, value_origin, kv.second, shape, assigned);
      continue;
    }
    if (shape.IsSection(table_child)) {
      Remember(child, value_origin);
      sections.insert(child);
      Scan(shape, kv.second, table_child, child, why, assigned);
      continue;
    }
    // unknown: suggest the nearest name known at this level, or (where the shape asks) list
    // a small level's names
    const std::string best = shape.NearestName(section, name);
    std::string hint = best.empty() ? std::string() : " (did you mean '" + best + "'?)";
    const std::vector<std::string> names = shape.NamesIn(section);
    if (best.empty() && shape.list_names_when_none_near && !names.empty() && names.size() <= 8) {
      for (const auto& n : names) hint += (hint.empty() ? " (expected one of " : ", ") + n;
      hint += ")";
    }
    Fail(key_origin, child, "unknown key" + hint);
  }
}

// names joined by dots ("ps1.sun_planet1"): what a planetary set names its planets and meshes
bool IsDottedName(const std::string& s) {
  std::size_t start = 0;
  while (true) {
    const auto dot = s.find('.', start);
    if (!IsKeyName(s.substr(start, dot == std::string::npos ? std::string::npos : dot - start))) return false;
    if (dot == std::string::npos) return true;
    start = dot + 1;
  }
}

Value Reading::ReadValue(const KeySpec& key, const std::string& path, const YAML::Node& n) const {
  const Origin& at = OriginOf(path);
  const FailFn fail = [&](const std::string& msg) { Fail(at, path, msg); };
  const bool plain = n.IsScalar() && n.Tag() == "?";
  switch (key.kind) {
    case Kind::kNumber: return ReadNumber(n, plain, fail);
    case Kind::kInteger: return ReadInteger(n, plain, fail);
    case Kind::kBoolean:
      try {
        if (!plain) throw YAML::BadConversion(n.Mark());
        return n.as<bool>();
      } catch (const YAML::BadConversion&) {
        fail("expected true or false, got " + Describe(n));
      }
      break;
    case Kind::kChoice: {
      const std::string v = n.IsScalar() ? n.Scalar() : "";
      for (std::size_t i = 0; i < key.choices.size(); ++i)
        if (v == key.choices[i]) return static_cast<std::int64_t>(i);
      std::string list;
      for (const auto& o : key.choices) list += (list.empty() ? "" : ", ") + o;
      fail("expected one of " + list + ", got " + Describe(n));
      break;
    }
    case Kind::kPath:
      if (!n.IsScalar()) fail("expected a file name, got " + Describe(n));
      return n.Scalar();
    case Kind::kWord:
      if (!n.IsScalar()) fail("expected a word, got " + Describe(n));
      return n.Scalar();
    case Kind::kName:
      if (!plain || !IsDottedName(n.Scalar()))
        fail("expected a name (a letter, then letters, digits and _; or such names joined by dots, as a "
             "planetary set's ps1.planet1), got " + Describe(n));
      return n.Scalar();
    case Kind::kList:
    case Kind::kSection: break;
  }
  fail("internal: not a scalar key");
  return {};
}

std::optional<Value> Reading::Read(const KeySpec& key, const std::string& path) const {
  auto it = values.find(path);
  if (it == values.end()) return std::nullopt;
  const Value v = ReadValue(key, path, it->second);
  if (key.Ranged() && !key.range.Contains(AsNumber(v))) Fail(OriginOf(path), path, RangeMessage(key, AsNumber(v)));
  return v;
}

// a required key that is absent: name the outermost missing piece, at its parent
void Reading::RequirePresent(const std::string& path, const std::string& when) const {
  if (values.count(path)) return;
  std::string missing = path, parent;
  while (true) {
    const auto cut = missing.find_last_of(".[");
    parent = cut == std::string::npos ? "" : missing.substr(0, cut);
    if (parent.empty() || sections.count(parent)) break;
    missing = parent;
  }
  Fail(parent.empty() ? Origin{} : OriginOf(parent), missing,
           "missing required key" + (when.empty() ? std::string() : " (needed when " + when + ")"));
}

// a key given where it does not matter (task.speed_rpm with the three-stage task) warns once
void WarnUnused(const std::string& where, const std::string& path, const std::string& when) {
  static std::mutex mu;
  static std::set<std::string> warned;
  std::lock_guard<std::mutex> lock(mu);
  if (!warned.insert(where + path).second) return;
  std::cerr << "gearsim: warning: " << where << ": " << path << " is not used here (it matters when " << when
            << ")\n";
}

void WarnAt(const std::string& where, const std::string& path, const std::string& message) {
  static std::mutex mu;
  static std::set<std::string> warned;
  std::lock_guard<std::mutex> lock(mu);
  if (!warned.insert(where + path).second) return;
  std::cerr << "gearsim: warning: " << where << ": " << path << ": " << message << "\n";
}

// --set key.path=value: the value (YAML) replaces or adds the node at the path
void ApplyOverride(YAML::Node root, const std::string& text, std::map<std::string, std::string>* assigned) {
  const auto eq = text.find('=');
  auto fail = [&](const std::string& msg) { throw ConfigError("--set " + Shorten(text, 80) + ": " + msg); };
  if (eq == std::string::npos || eq == 0) fail("expected key.path=value");
  const std::string path = text.substr(0, eq), value_text = text.substr(eq + 1);
  if (path.size() > kMaxTokenChars)
    fail("the key path is " + std::to_string(path.size()) + " characters long (at most " +
         std::to_string(kMaxTokenChars) + ")");
  if (!IsKeyPath(path)) fail("'" + path + "' is not a key path (like contact.half_backlash_um)");
  YAML::Node value;
  try {
    const std::vector<YAML::Node> docs = ParseYaml(value_text, "--set " + text);
    value = docs.empty() ? YAML::Node() : docs.front();
  } catch (const ConfigError& e) {
    fail("the value is not valid YAML (" + std::string(e.what()).substr(std::string(e.what()).rfind(": ") + 2) + ")");
  }
  // walk to the parent, making sections on the way
  std::vector<std::string> parts;
  std::string dotted;  // "a[2].b" -> "a.[2].b"
  for (char ch : path) dotted += ch == '[' ? std::string(".[") : std::string(1, ch);
  std::stringstream ss(dotted);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    if (p[0] == '[') {
      const std::size_t idx = std::stoul(p.substr(1, p.size() - 2));
      if (!cur.IsSequence() || idx >= cur.size())
        fail("there is no element " + std::to_string(idx) + " to set");
      if (last) {
        cur[idx] = value;
      } else {
        YAML::Node next;
        next.reset(cur[idx]);
        cur.reset(next);
      }
      continue;
    }
    if (!cur.IsMap() && !cur.IsNull()) fail("cannot set a key below a value that is not a mapping");
    if (last) {
      cur[p] = value;
      break;
    }
    if (!cur[p].IsDefined() || cur[p].IsNull()) cur[p] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next;
    next.reset(cur[p]);
    cur.reset(next);
  }
  (*assigned)[path] = text;
}

namespace {
// a fail that returns is followed by the bare sentence
FailFn Throwing(const ScalarFail& fail) {
  return [fail](const std::string& m) {
    fail(m);
    throw ConfigError(m);
  };
}
bool Plain(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "?"; }
}  // namespace

double ReadYamlNumber(const YAML::Node& n, const ScalarFail& fail) { return ReadNumber(n, Plain(n), Throwing(fail)); }

std::int64_t ReadYamlInteger(const YAML::Node& n, const ScalarFail& fail) {
  return ReadInteger(n, Plain(n), Throwing(fail));
}

// as ReadValue reads a kBoolean key
bool ReadYamlBoolean(const YAML::Node& n, const ScalarFail& fail) {
  try {
    if (Plain(n)) return n.as<bool>();
  } catch (const YAML::BadConversion&) {
  }
  Throwing(fail)("expected true or false, got " + Describe(n));
  return false;
}

std::string DescribeYamlNode(const YAML::Node& n) { return Describe(n); }

std::vector<YAML::Node> ParseYamlDocuments(const std::string& text, const std::string& source) {
  return ParseYaml(text, source);
}

// NearestName's rule, over a list of names instead of a section of the key table
std::string NearestWord(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 4) + 1;
  for (const auto& n : known) {
    const auto d = EditDistance(name, n);
    if (d < best_d) best_d = d, best = n;
  }
  return best;
}

}  // namespace gearilc::config
