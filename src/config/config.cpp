// The config reader, writer and validation, all driven by the key table. Reading is three
// passes: the document's shape against the table (unknown, duplicate and non-scalar keys,
// deprecated spellings), then every key's value in table order (type, syntax, range), then
// Config::Check() for what relates keys to each other. Every failure is one line naming
// the file position (or the --set assignment), the key path and what is wrong.

#include "gearilc/config/config.hpp"
#include "gearilc/config/lexical.hpp"

#include <sys/resource.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "gearilc/config/key_table.hpp"
#include "gearilc/config/table_file.hpp"
#include "gearilc/model/mesh_model.hpp"
#include "gearilc/config/yaml_scalars.hpp"

namespace gearilc {

namespace {

using config::Key;
using config::Keys;
using config::Kind;
using config::Value;
using config::IsDecimalNumber;
using config::IsInteger;
using config::IsKeyName;
using config::IsKeyPath;
using config::kMaxTokenChars;
using config::Shorten;

using config::EditDistance;  // "did you mean" on misspelled keys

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

// the shape the table gives the document: which paths are sections, keys and lists
struct Shape {
  std::map<std::string, const Key*> keys;        // table path (or alias) -> key
  std::set<std::string> sections;                // "gear", "stiffness.harmonics[]", ...
  std::map<std::string, std::set<std::string>> children;  // section -> names below it

  void AddPath(const std::string& path, const Key* key) {
    keys[path] = key;
    std::string p = path;
    while (true) {
      const auto dot = p.find_last_of('.');
      const std::string parent = dot == std::string::npos ? "" : p.substr(0, dot);
      children[parent].insert(dot == std::string::npos ? p : p.substr(dot + 1));
      if (parent.empty()) break;
      sections.insert(parent);
      p = parent;
    }
  }
  Shape() {
    for (const auto& k : Keys()) {
      AddPath(k.path, &k);
      for (const auto& a : k.aliases) AddPath(a, &k);
      // a list element is a section of its own: "stiffness.harmonics[]"
      for (const auto& f : k.fields) {
        keys[f.path] = &f;
        sections.insert(k.path + "[]");
        children[k.path + "[]"].insert(f.Name());
      }
    }
  }
};

const Shape& TheShape() {
  static const Shape s;
  return s;
}

// where a path's node came from: a file position, or a --set assignment
struct Origin {
  YAML::Mark mark = YAML::Mark::null_mark();  // null: no position (a key not in the file)
  std::string assignment;                      // non-empty: the --set text
};

class Context {
 public:
  // a dict from Python arrives as one line of JSON: its columns locate nothing for the user
  explicit Context(std::string file) : file_(std::move(file)), located_(file_ != "(dict)") {}

  [[noreturn]] void Fail(const Origin& at, const std::string& key_path, const std::string& msg) const {
    const std::string key = Shown(key_path);
    std::ostringstream os;
    if (!at.assignment.empty()) {
      // the key, when it is not the one assigned (a field inside an assigned list)
      const std::string assigned = at.assignment.substr(0, at.assignment.find('='));
      os << "--set " << config::Shorten(at.assignment, 80) << ": " << (key == assigned || key.empty() ? "" : key + ": ") << msg;
    } else if (at.mark.is_null() || !located_) {
      os << file_ << ": " << key << ": " << msg;  // no position to show
    } else {
      os << file_ << ":" << at.mark.line + 1 << ":" << at.mark.column + 1 << ": " << key << ": " << msg;
    }
    throw ConfigError(os.str());
  }
  // a failure of a key path: point at the key if it was read; a key the file does not have
  // is named as such, with the value it took (its default), at no position
  [[noreturn]] void Fail(const Invalid& bad, const Config& c) const {
    for (std::string key = bad.key; !key.empty();) {
      auto it = origins_.find(key);
      if (it != origins_.end()) {
        if (key == bad.key || !it->second.assignment.empty()) Fail(it->second, bad.key, bad.message);
        break;  // only a section of it was read
      }
      const auto cut = key.find_last_of(".[");
      key = cut == std::string::npos ? "" : key.substr(0, cut);
    }
    std::string took;
    if (auto v = config::FileValue(c, bad.key)) {
      char buf[48];
      std::snprintf(buf, sizeof buf, "%.10g", *v);
      took = " (not in the file; it took " + std::string(buf) + ")";
    }
    Fail(Origin{}, bad.key + took, bad.message);
  }

  void Remember(const std::string& path, const Origin& o) { origins_[path] = o; }
  // a drivetrain mesh's sections are read as the top-level sections they hold: its paths
  // are shown under the mesh ("gear.module_mm" as "drivetrain.meshes[1].geometry.module_mm")
  void ShowUnder(std::size_t mesh) { mesh_ = mesh; }
  std::string Shown(const std::string& key) const {
    if (!mesh_) return key;
    if (key == "(top level)" || key.empty()) return "drivetrain.meshes[" + std::to_string(*mesh_) + "]";
    return config::MeshKeyPath(*mesh_, key);
  }
  const Origin& OriginOf(const std::string& path) const {
    static const Origin none;
    auto it = origins_.find(path);
    return it == origins_.end() ? none : it->second;
  }

  // present values by their canonical path (aliases resolved), and the sections present
  std::map<std::string, YAML::Node> values;
  std::set<std::string> sections;

 private:
  std::string file_;
  bool located_ = true;
  std::map<std::string, Origin> origins_;
  std::optional<std::size_t> mesh_;  // reading this drivetrain mesh's sections
};

// a deprecated spelling warns once per process
void WarnDeprecated(const std::string& where, const std::string& old_path, const std::string& new_path) {
  static std::mutex mu;
  static std::set<std::string> warned;
  std::lock_guard<std::mutex> lock(mu);
  if (!warned.insert(old_path).second) return;
  std::cerr << "gearsim: warning: " << where << ": " << old_path << " is deprecated; write " << new_path
            << " (it means the same)\n";
}

std::string Where(const std::string& file, const Origin& o) {
  if (!o.assignment.empty()) return "--set " + config::Shorten(o.assignment, 80);
  if (o.mark.is_null()) return file;
  return file + ":" + std::to_string(o.mark.line + 1) + ":" + std::to_string(o.mark.column + 1);
}

void Scan(Context* ctx, const std::string& file, const YAML::Node& node, const std::string& section,
          const std::string& path, const std::string& assignment,
          const std::map<std::string, std::string>& assigned);

// pass 1, a key the table knows: its value under the canonical path (aliases resolved);
// a list's elements are scanned as sections of their own
void ScanKey(Context* ctx, const std::string& file, const Key& key, const std::string& table_child,
             const std::string& child, const Origin& key_origin, const Origin& value_origin, const YAML::Node& value,
             const std::map<std::string, std::string>& assigned) {
  std::string canonical = child;
  if (table_child != key.path) {
    canonical = key.path;
    WarnDeprecated(Where(file, key_origin), table_child, key.path);
  }
  if (ctx->values.count(canonical))
    ctx->Fail(key_origin, child, "given twice (also as " + canonical + " or its old spelling)");
  ctx->Remember(canonical, value_origin);
  ctx->values[canonical] = value;
  if (key.kind != Kind::kList) return;
  if (!value.IsSequence()) ctx->Fail(value_origin, canonical, "expected a sequence, got " + Describe(value));
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string element = canonical + "[" + std::to_string(i) + "]";
    ctx->Remember(element, Origin{value[i].Mark(), value_origin.assignment});
    ctx->sections.insert(element);
    Scan(ctx, file, value[i], key.path + "[]", element, value_origin.assignment, assigned);
  }
}

// the nearest name known at a level: a few edits, or a quarter of a long name (a dropped
// unit suffix); empty when none is near
std::string NearestName(const std::string& section, const std::string& name) {
  const Shape& shape = TheShape();
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 4) + 1;
  auto known = shape.children.find(section);
  if (known == shape.children.end()) return best;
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

// pass 1: the document's shape. section: the table path of this mapping; path: its real path
void Scan(Context* ctx, const std::string& file, const YAML::Node& node, const std::string& section,
          const std::string& path, const std::string& assignment,
          const std::map<std::string, std::string>& assigned) {
  const Shape& shape = TheShape();
  if (!node.IsMap())
    ctx->Fail(Origin{node.Mark(), assignment}, path.empty() ? "(top level)" : path,
              "expected a mapping, got " + Describe(node));
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      ctx->Fail(Origin{kv.first.Mark(), assignment}, path.empty() ? "(top level)" : path,
                "a key must be a plain word, got " + Describe(kv.first));
    const std::string name = kv.first.Scalar();
    if (!IsKeyName(name))
      ctx->Fail(Origin{kv.first.Mark(), assignment}, path.empty() ? "(top level)" : path,
                Describe(kv.first) + " is not a key (a key is letters, digits and _)");
    const std::string child = Join(path, name), table_child = Join(section, name);
    auto a = assigned.find(child);
    const std::string why = a != assigned.end() ? a->second : assignment;
    const Origin key_origin{kv.first.Mark(), why}, value_origin{kv.second.Mark(), why};
    if (auto s = seen.find(name); s != seen.end())
      ctx->Fail(key_origin, child, "given twice (first at line " + std::to_string(s->second.line + 1) + ")");
    seen[name] = kv.first.Mark();
    auto k = shape.keys.find(table_child);
    if (k != shape.keys.end()) {
      ScanKey(ctx, file, *k->second, table_child, child, key_origin, value_origin, kv.second, assigned);
      continue;
    }
    if (shape.sections.count(table_child)) {
      ctx->Remember(child, value_origin);
      ctx->sections.insert(child);
      Scan(ctx, file, kv.second, table_child, child, why, assigned);
      continue;
    }
    // unknown: suggest the nearest name known at this level
    const std::string best = NearestName(section, name);
    ctx->Fail(key_origin, child,
              "unknown key" + (best.empty() ? std::string() : " (did you mean '" + best + "'?)"));
  }
}

// pass 2: one value of a key, checked for its kind and syntax (its range comes after)
using Fail = std::function<void(const std::string&)>;

double ReadNumber(const YAML::Node& n, bool plain, const Fail& fail) {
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

std::int64_t ReadInteger(const YAML::Node& n, bool plain, const Fail& fail) {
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

Value ReadValue(const Context& ctx, const Key& key, const std::string& path, const YAML::Node& n) {
  const Origin& at = ctx.OriginOf(path);
  const Fail fail = [&](const std::string& msg) { ctx.Fail(at, path, msg); };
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
    case Kind::kName:
      if (!plain || !IsKeyName(n.Scalar()))
        fail("expected a name (a letter, then letters, digits and _), got " + Describe(n));
      return n.Scalar();
    case Kind::kList:
    case Kind::kSection: break;
  }
  fail("internal: not a scalar key");
  return {};
}

// a range failure's sentence, for the side that failed: "b_half must be >= 0", or past a
// sanity bound "b_half must be <= 10000 (a sanity bound: ...)"
std::string RangeMessage(const Key& key, double v) {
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

double AsNumber(const Value& v) {
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (auto b = std::get_if<bool>(&v)) return *b ? 1.0 : 0.0;
  return 0.0;
}

bool Ranged(const Key& key) { return key.kind == Kind::kNumber || key.kind == Kind::kInteger; }

// a key's value from the file (converted to the member's unit) into the config
void ReadKey(Context* ctx, const Key& key, const std::string& path, std::size_t element, Config* c) {
  if (key.kind == Kind::kSection) return;  // read as its own sections (ReadMeshModels)
  auto it = ctx->values.find(path);
  if (it == ctx->values.end()) return;
  Value v = ReadValue(*ctx, key, path, it->second);
  // a choice held as a word takes the word, one held as an enum its index
  if (key.kind == Kind::kChoice && std::holds_alternative<std::string>(key.get(*c, element)))
    v = key.choices.at(static_cast<std::size_t>(std::get<std::int64_t>(v)));
  if (Ranged(key) && !key.range.Contains(AsNumber(v)))
    ctx->Fail(ctx->OriginOf(path), path, RangeMessage(key, AsNumber(v)));
  if (auto d = std::get_if<double>(&v)) v = config::ToMember(key.conversion, *d);
  key.set(*c, element, v);
}

// a required key that is absent: name the outermost missing piece, at its parent
void RequirePresent(const Context& ctx, const std::string& path, const std::string& when = "") {
  if (ctx.values.count(path)) return;
  std::string missing = path, parent;
  while (true) {
    const auto cut = missing.find_last_of(".[");
    parent = cut == std::string::npos ? "" : missing.substr(0, cut);
    if (parent.empty() || ctx.sections.count(parent)) break;
    missing = parent;
  }
  ctx.Fail(parent.empty() ? Origin{} : ctx.OriginOf(parent), missing,
           "missing required key" + (when.empty() ? std::string() : " (needed when " + when + ")"));
}

void ReadAll(Context* ctx, Config* c) {
  for (const auto& key : Keys()) {
    if (key.kind != Kind::kList) {
      ReadKey(ctx, key, key.path, 0, c);
      continue;
    }
    auto it = ctx->values.find(key.path);
    if (it == ctx->values.end()) continue;
    const std::size_t n = it->second.size();
    if (!key.range.Contains(static_cast<double>(n)))
      ctx->Fail(ctx->OriginOf(key.path), key.path, "the list has " + std::to_string(n) + " entries; it " +
                                                       key.range.Describe() + " entries");
    key.resize(*c, n);
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& f : key.fields) ReadKey(ctx, f, key.path + "[" + std::to_string(i) + "]." + f.Name(), i, c);
  }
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

// a table file named by a key: resolved against the config's folder (the working folder for
// standard input, the built-in config and --set), read, its rows checked by the model
void LoadTable(Context* ctx, const std::string& source, const Key& key, const std::string& path, std::size_t element,
               Config* c) {
  const Value v = key.get(*c, element);
  const std::string name = std::get<std::string>(v);
  const Origin& at = ctx->OriginOf(path);
  if (name.empty()) {
    // a table the model needs, given as "": say so (not "no table was read" later)
    if (key.required && ctx->values.count(path)) ctx->Fail(at, path, "the path is empty: give the CSV file's name");
    return;
  }
  namespace fs = std::filesystem;
  fs::path file(name);
  const bool from_file = at.assignment.empty() && source != "-" && fs::exists(source);
  if (file.is_relative() && from_file) file = fs::path(source).parent_path() / file;
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(file, ec), ec);
  const std::string shown = ec ? file.string() : resolved.string();
  if (!fs::is_regular_file(shown, ec))
    ctx->Fail(at, path, "cannot open the table '" + shown + "'" +
                            (fs::exists(shown, ec) ? " (not a regular file)" : ": no such file") +
                            (from_file && fs::path(name).is_relative() ? " (a relative path is relative to the config file's folder)" : ""));
  key.set(*c, element, Value(shown));
  const config::CsvTable table = config::ReadCsv(shown, key.csv_columns, ctx->Shown(path));
  // each column within the range of the key it stands for (a TE of 1e300 um ran 40 s, then
  // failed with a 300-digit number)
  for (std::size_t col = 0; col < key.csv_bounds.size() && col < key.csv_columns.size(); ++col) {
    const Key* bound = key.csv_bounds[col].empty() ? nullptr : config::FindKey(key.csv_bounds[col]);
    if (!bound) continue;
    for (std::size_t row = 0; row < table.rows.size(); ++row) {
      const double x = table.rows[row][col];
      if (bound->range.Contains(x)) continue;
      char got[32];
      std::snprintf(got, sizeof got, "%.6g", x);
      config::FailRow(table,
                      TableProblem{row, static_cast<int>(col),
                                           "like " + bound->path + ", " + RangeMessage(*bound, x) + " (got " + got + ")"},
                      ctx->Shown(path));
    }
  }
  key.fill(*c, element, table.rows);
  if (key.check_rows)
    if (auto bad = key.check_rows(*c, element)) config::FailRow(table, *bad, ctx->Shown(path));
}

// a constant-speed task has no transient: the windows the file leaves out cover the steady
// state, from task.settle_s to the horizon (the metric windows are shifted by settle_s, so
// they are stored from 0), and so does the learning window, with the default ramp where it fits
void DefaultSteadyWindows(const Context& ctx, Config* c) {
  if (c->task.profile != SpeedProfile::kConstant) return;
  const double settle = c->task.settle_s, horizon = c->task.horizon_s;
  auto absent = [&](const char* path) { return ctx.values.count(path) == 0; };
  if (absent("windows.mid_start_s")) c->windows.mid_start_s = 0.0;
  // T - settle as a person writes it (0.3 - 0.1 is 0.19999999999999998 in binary): the
  // resolved YAML shows 0.2, and the window is the one the file would give by hand
  if (absent("windows.mid_end_s")) c->windows.mid_end_s = std::round((horizon - settle) * 1e12) / 1e12;
  if (absent("windows.steady_start_s")) c->windows.steady_start_s = 0.0;
  if (absent("learning.window_start_s")) c->learning.window_start_s = settle;
  if (absent("learning.window_end_s")) c->learning.window_end_s = horizon;
  if (absent("learning.window_ramp_s"))
    c->learning.window_ramp_s =
        std::min(c->learning.window_ramp_s, 0.25 * (c->learning.window_end_s - c->learning.window_start_s));
}

// the sections a drivetrain mesh holds, and the keys of them it reads (a geometry has no inertias)
bool MeshSectionKey(const Key& key) { return config::IsMeshSectionKey(key.path); }

// after every value is read: what is required under the chosen models, what is given but
// does not matter, then the tables; only: the keys to complete (a mesh's sections), all when null
void Complete(Context* ctx, const std::string& source, Config* c, bool (*only)(const Key&) = nullptr) {
  auto one = [&](const Key& key, const std::string& path, std::size_t element) {
    if (key.kind == Kind::kSection) return;
    const bool applies = key.Applies(*c, element);
    if (key.required && applies) RequirePresent(*ctx, path, key.applies_when);
    if (!applies && ctx->values.count(path))
      WarnUnused(Where(source, ctx->OriginOf(path)), ctx->Shown(path), key.AppliesWhen(*c));
    if (applies && key.kind == Kind::kPath) LoadTable(ctx, source, key, path, element, c);
  };
  for (const auto& key : Keys()) {
    if (only && !only(key)) continue;
    one(key, key.path, 0);
    if (key.kind != Kind::kList || !key.Applies(*c, 0)) continue;
    for (std::size_t i = 0; i < key.size(*c); ++i)
      for (const auto& f : key.fields) one(f, key.path + "[" + std::to_string(i) + "]." + f.Name(), i);
  }
}

// a drivetrain mesh's geometry, stiffness, transmission_error and contact: read by the keys
// of the sections gear, stiffness, transmission_error and contact, as a document of their
// own whose paths are shown under the mesh, into the mesh's params
void ReadMeshModels(Context* ctx, const std::string& source, const std::map<std::string, std::string>& assigned,
                    Config* c) {
  for (std::size_t i = 0; i < c->drivetrain.meshes.size(); ++i) {
    const std::string prefix = "drivetrain.meshes[" + std::to_string(i) + "]";
    // a --set inside the mesh, under the section path it is read by
    std::map<std::string, std::string> inside;
    for (const auto& [path, text] : assigned) {
      if (path.rfind(prefix + ".", 0) != 0) continue;
      const std::string rest = path.substr(prefix.size() + 1);
      inside[rest.rfind("geometry", 0) == 0 ? "gear" + rest.substr(8) : rest] = text;
    }
    YAML::Node root(YAML::NodeType::Map);
    for (const auto& [name, section] : {std::pair{"geometry", "gear"}, {"stiffness", "stiffness"},
                                        {"transmission_error", "transmission_error"}, {"contact", "contact"}})
      if (auto it = ctx->values.find(prefix + "." + name); it != ctx->values.end()) root[section] = it->second;
    Context sub(source);
    sub.ShowUnder(i);
    Config mesh;
    mesh.source = source;
    Scan(&sub, source, root, "", "", "", inside);
    for (const auto& [path, node] : sub.values)
      if (path.rfind("gear.inertia", 0) == 0)
        sub.Fail(sub.OriginOf(path), path, "unknown key (a mesh's geometry is module_mm, teeth_pinion, teeth_gear, "
                                           "pressure_angle_deg; a body's inertia is in drivetrain.bodies)");
    ReadAll(&sub, &mesh);
    Complete(&sub, source, &mesh, MeshSectionKey);
    if (auto bad = CheckMeshModel(mesh.gear)) sub.Fail(*bad, mesh);
    c->drivetrain.meshes[i].params = mesh.gear;
  }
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

Config Parse(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  Context ctx(source);
  const std::vector<YAML::Node> docs = ParseYaml(text, source);
  if (docs.size() > 1)
    ctx.Fail(Origin{docs[1].Mark(), ""}, "(top level)",
             "a second YAML document: a config is one document (remove the '---' and what follows)");
  YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
  if ((!root.IsDefined() || root.IsNull()) && overrides.empty())
    ctx.Fail(Origin{}, "(top level)", "the config is empty");
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::map<std::string, std::string> assigned;
  for (const auto& o : overrides) ApplyOverride(root, o, &assigned);

  Config c;
  c.source = source;
  c.overrides = overrides;
  Scan(&ctx, source, root, "", "", "", assigned);
  ReadAll(&ctx, &c);
  ReadMeshModels(&ctx, source, assigned, &c);
  DefaultSteadyWindows(ctx, &c);
  Complete(&ctx, source, &c);
  if (auto bad = c.Check()) ctx.Fail(*bad, c);
  return c;
}

// the resolved YAML: every key in table order, sections opened and closed as paths change
class Writer {
 public:
  explicit Writer(YAML::Emitter* e) : e_(e) {}
  void Enter(const std::vector<std::string>& sections) {
    std::size_t common = 0;
    while (common < open_.size() && common < sections.size() && open_[common] == sections[common]) ++common;
    while (open_.size() > common) {
      *e_ << YAML::EndMap;
      open_.pop_back();
    }
    for (std::size_t i = common; i < sections.size(); ++i) {
      *e_ << YAML::Key << sections[i] << YAML::Value << YAML::BeginMap;
      open_.push_back(sections[i]);
    }
  }
  void Close() { Enter({}); }

 private:
  YAML::Emitter* e_;
  std::vector<std::string> open_;
};

// the shortest decimal that reads back to exactly this member (through the unit's
// conversion), so the resolved YAML round-trips bit for bit: 50 um stays "50", not the
// 49.999999999999986 that 50e-6 x 1e6 gives
std::string FileNumber(config::Conversion conv, double member) {
  char buf[40];
  // the fewest significant digits that map back, then that double in its shortest spelling
  auto exact = [&](double f, std::string* out) {
    for (int prec = 1; prec <= 17; ++prec) {
      std::snprintf(buf, sizeof buf, "%.*g", prec, f);
      const double d = std::strtod(buf, nullptr);
      if (config::ToMember(conv, d) == member) {
        const auto r = std::to_chars(buf, buf + sizeof buf, d);
        *out = std::string(buf, r.ptr);
        return true;
      }
    }
    return false;
  };
  std::string out;
  const double f = config::ToFile(conv, member);
  if (exact(f, &out)) return out;
  // no decimal of the converted value maps back: the neighbouring doubles may
  double up = f, down = f;
  for (int i = 0; i < 16; ++i) {
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    if (exact(up, &out)) return out;
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    if (exact(down, &out)) return out;
  }
  const auto r = std::to_chars(buf, buf + sizeof buf, f);
  return std::string(buf, r.ptr);
}

void EmitValue(YAML::Emitter& e, const Key& key, const Config& c, std::size_t element, bool for_hash) {
  const Value v = key.get(c, element);
  switch (key.kind) {
    case Kind::kPath:
      // the hash takes a table's content, not where it lies
      if (for_hash && key.digest) e << "fnv1a:" + Fnv1a(key.digest(c, element));
      else e << YAML::DoubleQuoted << std::get<std::string>(v);
      break;
    case Kind::kName: e << std::get<std::string>(v); break;
    case Kind::kNumber: e << FileNumber(key.conversion, std::get<double>(v)); break;
    case Kind::kInteger: e << static_cast<long long>(std::get<std::int64_t>(v)); break;
    case Kind::kBoolean: e << std::get<bool>(v); break;
    case Kind::kChoice:
      if (auto word = std::get_if<std::string>(&v)) e << *word;
      else e << key.choices.at(static_cast<std::size_t>(std::get<std::int64_t>(v)));
      break;
    case Kind::kList:
    case Kind::kSection: break;
  }
}

std::optional<Invalid> CheckRange(const Key& key, const Config& c, std::size_t element, const std::string& path) {
  if (key.kind == Kind::kPath || key.kind == Kind::kName || key.kind == Kind::kSection) return std::nullopt;
  if (key.kind == Kind::kChoice) {
    const Value v = key.get(c, element);
    const auto* word = std::get_if<std::string>(&v);
    if (word && std::find(key.choices.begin(), key.choices.end(), *word) == key.choices.end())
      return Invalid{path, "unknown choice '" + *word + "'"};
    return std::nullopt;
  }
  if (!Ranged(key)) return std::nullopt;
  const Value v = key.get(c, element);
  double file = AsNumber(v);
  if (std::holds_alternative<double>(v)) file = config::ToFile(key.conversion, file);
  if (!key.range.Contains(file)) return Invalid{path, RangeMessage(key, file)};
  return std::nullopt;
}

}  // namespace

std::optional<Invalid> Config::Check() const {
  // every key's own range
  for (const auto& key : Keys()) {
    if (key.kind != Kind::kList) {
      if (auto bad = CheckRange(key, *this, 0, key.path)) return bad;
      continue;
    }
    const std::size_t n = key.size(*this);
    if (!key.range.Contains(static_cast<double>(n)))
      return Invalid{key.path, "the list " + key.range.Describe() + " entries"};
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& f : key.fields)
        if (auto bad = CheckRange(f, *this, i, key.path + "[" + std::to_string(i) + "]." + f.Name())) return bad;
  }
  // a drivetrain mesh's sections, by the keys of the sections they hold
  for (std::size_t i = 0; i < drivetrain.meshes.size(); ++i) {
    Config mesh;
    mesh.gear = drivetrain.meshes[i].params;
    for (const auto& key : Keys())
      if (MeshSectionKey(key) && key.kind != Kind::kList)
        if (auto bad = CheckRange(key, mesh, 0, key.path))
          return Invalid{config::MeshKeyPath(i, bad->key), bad->message};
  }
  // then what relates keys to each other
  return LearningProblem::Check();
}

Config WithProblem(const Config& config, const LearningProblem& problem) {
  Config c = config;
  static_cast<LearningProblem&>(c) = problem;
  return c;
}

void Validate(const Config& config) {
  if (auto bad = config.Check()) throw ConfigError(bad->key + ": " + bad->message);
}

Config LoadConfigFromString(const std::string& text, const std::string& source,
                            const std::vector<std::string>& overrides) {
  return Parse(text, source, overrides);
}

namespace {
// why a config file cannot be read, with what to do about it
std::string CannotOpen(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    std::string hint = "cannot open the config file: no such file";
    // what there is to choose from: the file's own folder, else ./configs
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty() || !fs::is_directory(dir, ec)) dir = "configs";
    std::vector<std::string> found;
    if (fs::is_directory(dir, ec))
      for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.path().extension() == ".yaml" || entry.path().extension() == ".yml")
          found.push_back(entry.path().string());
    std::sort(found.begin(), found.end());
    if (!found.empty()) {
      hint += " (configs in " + dir.string() + ":";
      for (const auto& f : found) hint += " " + f;
      hint += ")";
    }
    return hint + "; without a config the command runs the built-in nominal case, and "
                  "`gearsim config > my.yaml` writes it as a start for your own";
  }
  if (fs::is_directory(path, ec)) return "cannot open the config file: it is a folder";
  return "cannot open the config file: permission denied or unreadable";
}
}  // namespace

Config LoadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  std::stringstream ss;
  if (path == "-") {
    ss << std::cin.rdbuf();
    return LoadConfigFromString(ss.str(), "-", overrides);
  }
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": " + CannotOpen(path));
  ss << in.rdbuf();
  return LoadConfigFromString(ss.str(), path, overrides);
}

namespace {
// the keys in table order under a section prefix ("" for all, "stiffness." for a mesh's
// stiffness), their paths written without it
void EmitKeys(YAML::Emitter& e, const Config& c, bool for_hash, const std::string& prefix);

void EmitField(YAML::Emitter& e, const Key& f, const Config& c, std::size_t i, bool for_hash) {
  if (f.kind != Kind::kSection) {
    EmitValue(e, f, c, i, for_hash);
    return;
  }
  // a drivetrain mesh's section: the keys of the section it holds, on the mesh's params
  Config mesh;
  mesh.gear = c.drivetrain.meshes[i].params;
  e << YAML::BeginMap;
  EmitKeys(e, mesh, for_hash, f.section_of + ".");
  e << YAML::EndMap;
}

// a name left empty (a load's mesh when it names a body, the default learning mesh) is not
// given: it is left out, so the resolved YAML reads back (an empty name is not a name)
bool Unnamed(const Key& key, const Config& c, std::size_t element) {
  return key.kind == Kind::kName && std::get<std::string>(key.get(c, element)).empty();
}

void EmitKeys(YAML::Emitter& e, const Config& c, bool for_hash, const std::string& prefix) {
  Writer w(&e);
  // a key that does not matter under the chosen models is left out (and so out of the hash)
  for (const auto& key : Keys()) {
    if (!prefix.empty() && (key.path.rfind(prefix, 0) != 0 || !MeshSectionKey(key))) continue;
    if (!key.Applies(c, 0) || Unnamed(key, c, 0)) continue;
    std::vector<std::string> parts;
    std::stringstream ss(key.path.substr(prefix.size()));
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    const std::string name = parts.back();
    parts.pop_back();
    w.Enter(parts);
    e << YAML::Key << name << YAML::Value;
    if (key.kind != Kind::kList) {
      EmitValue(e, key, c, 0, for_hash);
      continue;
    }
    e << YAML::BeginSeq;
    for (std::size_t i = 0; i < key.size(c); ++i) {
      e << YAML::Flow << YAML::BeginMap;
      for (const auto& f : key.fields) {
        if (!f.Applies(c, i) || Unnamed(f, c, i)) continue;
        e << YAML::Key << f.Name() << YAML::Value;
        EmitField(e, f, c, i, for_hash);
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  w.Close();
}

std::string Emit(const Config& c, bool for_hash) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  EmitKeys(e, c, for_hash, "");
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}
}  // namespace

// FNV-1a 64-bit, as 16 hex digits
std::string Fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string ToYaml(const Config& c) { return Emit(c, false); }

// the resolved YAML with every table replaced by its content's hash
std::string ConfigHash(const Config& c) { return Fnv1a(Emit(c, true)); }

// the reader's rules for the other YAML files (yaml_scalars.hpp): the functions above, as they are
namespace config {

namespace {
// a fail that returns is followed by the bare sentence
gearilc::Fail Throwing(const ScalarFail& fail) {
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

std::optional<std::string> RangeProblem(const Key& key, double file_value) {
  if (!Ranged(key) || key.range.Contains(file_value)) return std::nullopt;
  return RangeMessage(key, file_value);
}

}  // namespace config

}  // namespace gearilc
