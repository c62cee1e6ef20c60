// The config file: read by the key-table reader (config/reader.hpp) over the config's key
// table (keys.hpp) in three passes, the document's shape, every key's value in table order,
// then Config::Check() for what relates keys to each other; written back as the resolved
// YAML and hashed. Every failure is one line naming the file position (or the --set
// assignment), the key path and what is wrong.

#include "gearilc/io/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "gearilc/config/lexical.hpp"
#include "gearilc/config/reader.hpp"
#include "gearilc/config/table_file.hpp"
#include "gearilc/io/keys.hpp"
#include "gearilc/model/drivetrain.hpp"
#include "gearilc/model/mesh_model.hpp"
#include "gearilc/model/planetary_set.hpp"

namespace gearilc {

namespace {

using config::Key;
using config::Keys;
using config::Kind;
using config::Origin;
using config::RangeMessage;
using config::Reading;
using config::Value;

// the shape the key table gives a config
const config::Shape& TheShape() {
  static const config::Shape shape = [] {
    config::Shape s;
    for (const auto& k : Keys()) {
      s.Add(k);
      for (const auto& f : k.fields) s.AddField(k, f);
    }
    return s;
  }();
  return shape;
}

// a key's value from the file (converted to the member's unit) into the config
void ReadKey(Reading* ctx, const Key& key, const std::string& path, std::size_t element, Config* c) {
  if (key.kind == Kind::kSection) return;  // read as its own sections (ReadMeshModels)
  std::optional<Value> read = ctx->Read(key, path);
  if (!read) return;
  Value v = *read;
  // a choice held as a word takes the word, one held as an enum its index
  if (key.kind == Kind::kChoice && std::holds_alternative<std::string>(key.get(*c, element)))
    v = key.choices.at(static_cast<std::size_t>(std::get<std::int64_t>(v)));
  if (auto d = std::get_if<double>(&v)) v = config::ToMember(key.conversion, *d);
  key.set(*c, element, v);
}

void ReadAll(Reading* ctx, Config* c) {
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
      for (const auto& f : key.fields) ReadKey(ctx, f, key.path + "[" + std::to_string(i) + "]." + f.FieldName(), i, c);
  }
}

// a table file named by a key: resolved against the config's folder (the working folder for
// standard input, the built-in config and --set), read, its rows checked by the model
void LoadTable(Reading* ctx, const std::string& source, const Key& key, const std::string& path, std::size_t element,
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
void DefaultSteadyWindows(const Reading& ctx, Config* c) {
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
void Complete(Reading* ctx, const std::string& source, Config* c, bool (*only)(const Key&) = nullptr) {
  auto one = [&](const Key& key, const std::string& path, std::size_t element) {
    if (key.kind == Kind::kSection) return;
    const bool applies = key.Applies(*c, element);
    if (key.required && applies) ctx->RequirePresent(path, key.applies_when);
    if (!applies && ctx->values.count(path))
      config::WarnUnused(ctx->Where(ctx->OriginOf(path)), ctx->Shown(path), key.AppliesWhen(*c));
    if (applies && key.kind == Kind::kPath) LoadTable(ctx, source, key, path, element, c);
  };
  for (const auto& key : Keys()) {
    if (only && !only(key)) continue;
    one(key, key.path, 0);
    if (key.kind != Kind::kList || !key.Applies(*c, 0)) continue;
    for (std::size_t i = 0; i < key.size(*c); ++i)
      for (const auto& f : key.fields) one(f, key.path + "[" + std::to_string(i) + "]." + f.FieldName(), i);
  }
}

// a drivetrain mesh's geometry, stiffness, transmission_error and contact: read by the keys
// of the sections gear, stiffness, transmission_error and contact, as a document of their
// own whose paths are shown under the mesh, into the mesh's params
void ReadMeshModels(Reading* ctx, const std::string& source, const std::map<std::string, std::string>& assigned,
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
    Reading sub(source);
    sub.ShowWith([i](const std::string& key) {
      return key == "(top level)" || key.empty() ? "drivetrain.meshes[" + std::to_string(i) + "]" : MeshKeyPath(i, key);
    });
    Config mesh;
    mesh.source = source;
    sub.Scan(TheShape(), root, "", "", "", inside);
    for (const auto& [path, node] : sub.values)
      if (path.rfind("gear.inertia", 0) == 0)
        sub.Fail(sub.OriginOf(path), path, "unknown key (a mesh's geometry is module_mm, teeth_pinion, teeth_gear, "
                                           "pressure_angle_deg; a body's inertia is in drivetrain.bodies)");
    ReadAll(&sub, &mesh);
    Complete(&sub, source, &mesh, MeshSectionKey);
    if (auto bad = CheckMeshModel(mesh.gear)) sub.Fail(*bad, [&](const std::string& k) { return config::FileValue(mesh, k); });
    c->drivetrain.meshes[i].params = mesh.gear;
  }
}

// a planetary set's per-planet numbers (a sequence, or null), in the key's unit and range
void ReadSetNumbers(Reading* ctx, const Key& key, const std::string& path, std::vector<double>* out) {
  auto it = ctx->values.find(path);
  if (it == ctx->values.end() || it->second.IsNull()) return;
  const YAML::Node& n = it->second;
  if (!n.IsSequence() || n.size() == 0)
    ctx->Fail(ctx->OriginOf(path), path, "expected a sequence of numbers, one per planet, or null, got " +
                                             config::DescribeYamlNode(n));
  for (std::size_t k = 0; k < n.size(); ++k) {
    const std::string at = path + "[" + std::to_string(k) + "]";
    const Origin where{n[k].Mark(), ctx->OriginOf(path).assignment};
    const double v = config::ReadYamlNumber(n[k], [&](const std::string& m) { ctx->Fail(where, at, m); });
    if (!key.range.Contains(v)) ctx->Fail(where, at, RangeMessage(key, v));
    out->push_back(config::ToMember(key.conversion, v));
  }
}

// a planetary set's sun_planet or ring_planet: the sections stiffness, transmission_error and
// contact, read as a drivetrain mesh's are (ReadMeshModels), on the set's geometry
void ReadSetMesh(Reading* ctx, const std::string& source, const std::map<std::string, std::string>& assigned,
                 const std::string& path, const PlanetarySet& set, bool ring, GearParams* out) {
  Config mesh;
  mesh.source = source;
  mesh.gear.module_m = set.geometry.module_m;
  mesh.gear.pressure_angle_rad = set.geometry.pressure_angle_rad;
  // the teeth of the mesh as the expansion gives them: sun-planet (Z_s, Z_p), ring-planet (Z_p, Z_r)
  mesh.gear.teeth_pinion = static_cast<int>(ring ? set.planets.teeth : set.geometry.teeth_sun);
  mesh.gear.teeth_gear = static_cast<int>(ring ? set.geometry.teeth_ring : set.planets.teeth);
  auto it = ctx->values.find(path);
  YAML::Node root(YAML::NodeType::Map);
  if (it == ctx->values.end()) ctx->RequirePresent(path);  // fails: the set's meshes are required
  if (it != ctx->values.end()) {
    if (!it->second.IsMap())
      ctx->Fail(ctx->OriginOf(path), path, "expected a mapping of stiffness, transmission_error and contact, got " +
                                               config::DescribeYamlNode(it->second));
    for (const auto& kv : it->second) {
      const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (name == "stiffness" || name == "transmission_error" || name == "contact") {
        root[name] = kv.second;
        continue;
      }
      const Origin at{kv.first.Mark(), ctx->OriginOf(path).assignment};
      if (name == "geometry" || name == "gear")
        ctx->Fail(at, path + "." + name, "a set's meshes take the set's geometry (drivetrain.planetary_sets[].geometry)");
      const std::string near = config::NearestWord(name, {"stiffness", "transmission_error", "contact"});
      ctx->Fail(at, path + "." + name,
                "unknown key" + (near.empty() ? std::string(" (expected stiffness, transmission_error or contact)")
                                              : " (did you mean '" + near + "'?)"));
    }
  }
  std::map<std::string, std::string> inside;
  for (const auto& [p, text] : assigned)
    if (p.rfind(path + ".", 0) == 0) inside[p.substr(path.size() + 1)] = text;
  Reading sub(source);
  sub.ShowWith([path](const std::string& key) { return key == "(top level)" || key.empty() ? path : path + "." + key; });
  sub.Scan(TheShape(), root, "", "", ctx->OriginOf(path).assignment, inside);
  ReadAll(&sub, &mesh);
  // ISO 6336's stiffness needs the face geometry a set does not take, and is for external pairs
  if (mesh.gear.stiffness_model == StiffnessModel::kIso6336)
    sub.Fail(sub.OriginOf("stiffness.model"), "stiffness.model",
             "a planetary set's meshes take no face geometry (and the ring's mesh is internal, which ISO 6336's "
             "method B here does not cover): give harmonics or a table");
  Complete(&sub, source, &mesh, [](const Key& k) { return MeshSectionKey(k) && k.path.rfind("gear.", 0) != 0; });
  if (auto bad = CheckMeshModel(mesh.gear)) sub.Fail(*bad, [&](const std::string& k) { return config::FileValue(mesh, k); });
  *out = mesh.gear;
}

// every planetary set's numbers and meshes, then its own rules; then the sets expand into the
// drivetrain (model/planetary_set.hpp)
void ReadPlanetarySets(Reading* ctx, const std::string& source, const std::map<std::string, std::string>& assigned,
                       Config* c) {
  const Key* sets = config::FindKey("drivetrain.planetary_sets");
  for (std::size_t i = 0; i < c->drivetrain.planetary_sets.size(); ++i) {
    PlanetarySet& set = c->drivetrain.planetary_sets[i];
    const std::string prefix = "drivetrain.planetary_sets[" + std::to_string(i) + "].";
    for (const auto& f : sets->fields) {
      if (f.numbers) {
        auto& v = f.FieldName() == "planets.angles_deg" ? set.planets.angles_rad : set.planets.position_error_m;
        ReadSetNumbers(ctx, f, prefix + f.FieldName(), &v);
      }
    }
    // the set's own rules before its meshes are read on its geometry
    if (auto bad = CheckPlanetarySet(c->drivetrain, i))
      ctx->Fail(*bad, [&](const std::string& k) { return config::FileValue(*c, k); });
    ReadSetMesh(ctx, source, assigned, prefix + "sun_planet", set, false, &set.sun_planet);
    ReadSetMesh(ctx, source, assigned, prefix + "ring_planet", set, true, &set.ring_planet);
  }
}

// a set whose planets cannot be assembled on the ring and the sun at their angles: every
// planet k needs (Z_s + Z_r) psi_k / 2 pi whole (equally spaced: (Z_s + Z_r) / N whole); the
// model runs such a set (its phases are the geometry's), a real one cannot be built
void WarnPlanetaryAssembly(const Reading& ctx, const Config& c) {
  for (std::size_t i = 0; i < c.drivetrain.planetary_sets.size(); ++i) {
    const PlanetarySet& s = c.drivetrain.planetary_sets[i];
    const std::int64_t sum = s.geometry.teeth_sun + s.geometry.teeth_ring;
    const std::string at = "drivetrain.planetary_sets[" + std::to_string(i) + "].planets.";
    if (s.planets.angles_rad.empty()) {
      if (sum % s.planets.count != 0)
        config::WarnAt(ctx.Where(ctx.OriginOf(at + "count")), at + "count",
                       std::to_string(s.planets.count) + " equally spaced planets cannot be assembled: (Z_s + Z_r) / N = " +
                           std::to_string(sum) + " / " + std::to_string(s.planets.count) +
                           " is not whole (the set runs with its geometry's mesh phases)");
      continue;
    }
    for (std::size_t k = 0; k < s.planets.angles_rad.size(); ++k) {
      const double turns = static_cast<double>(sum) * s.planets.angles_rad[k] / (2.0 * 3.141592653589793);
      if (std::fabs(turns - std::round(turns)) > 1e-6) {
        config::WarnAt(ctx.Where(ctx.OriginOf(at + "angles_deg")), at + "angles_deg",
                       "planet " + std::to_string(k + 1) + " cannot be assembled at its angle: (Z_s + Z_r) psi / 360 deg = " +
                           std::to_string(turns) + " is not whole (the set runs with its geometry's mesh phases)");
        break;
      }
    }
  }
}

Config Parse(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  Reading ctx(source);
  const std::vector<YAML::Node> docs = config::ParseYamlDocuments(text, source);
  if (docs.size() > 1)
    ctx.Fail(Origin{docs[1].Mark(), ""}, "(top level)",
             "a second YAML document: a config is one document (remove the '---' and what follows)");
  YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
  if ((!root.IsDefined() || root.IsNull()) && overrides.empty())
    ctx.Fail(Origin{}, "(top level)", "the config is empty");
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::map<std::string, std::string> assigned;
  for (const auto& o : overrides) config::ApplyOverride(root, o, &assigned);

  Config c;
  c.source = source;
  c.overrides = overrides;
  ctx.Scan(TheShape(), root, "", "", "", assigned);
  ReadAll(&ctx, &c);
  ReadMeshModels(&ctx, source, assigned, &c);
  DefaultSteadyWindows(ctx, &c);
  Complete(&ctx, source, &c);
  if (!c.drivetrain.empty()) {
    ReadPlanetarySets(&ctx, source, assigned, &c);
    ExpandPlanetarySets(&c.drivetrain);
    WarnPlanetaryAssembly(ctx, c);
  }
  if (auto bad = c.Check()) ctx.Fail(*bad, [&](const std::string& k) { return config::FileValue(c, k); });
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
    case Kind::kName:
    case Kind::kWord: e << std::get<std::string>(v); break;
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

double AsNumber(const Value& v) {
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (auto b = std::get_if<bool>(&v)) return *b ? 1.0 : 0.0;
  return 0.0;
}

std::optional<Invalid> CheckRange(const Key& key, const Config& c, std::size_t element, const std::string& path) {
  if (key.kind == Kind::kPath || key.kind == Kind::kName || key.kind == Kind::kWord || key.kind == Kind::kSection)
    return std::nullopt;
  if (key.kind == Kind::kChoice) {
    const Value v = key.get(c, element);
    const auto* word = std::get_if<std::string>(&v);
    if (word && std::find(key.choices.begin(), key.choices.end(), *word) == key.choices.end())
      return Invalid{path, "unknown choice '" + *word + "'"};
    return std::nullopt;
  }
  if (!key.Ranged()) return std::nullopt;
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
        if (auto bad = CheckRange(f, *this, i, key.path + "[" + std::to_string(i) + "]." + f.FieldName())) return bad;
  }
  // a drivetrain mesh's sections, by the keys of the sections they hold
  for (std::size_t i = 0; i < drivetrain.meshes.size(); ++i) {
    Config mesh;
    mesh.gear = drivetrain.meshes[i].params;
    for (const auto& key : Keys())
      if (MeshSectionKey(key) && key.kind != Kind::kList)
        if (auto bad = CheckRange(key, mesh, 0, key.path))
          return Invalid{MeshKeyPath(i, bad->key), bad->message};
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
  if (f.numbers) {  // one number per element of a set, or null
    const auto& v = f.numbers(c, i);
    if (v.empty()) {
      e << YAML::Null;
      return;
    }
    e << YAML::Flow << YAML::BeginSeq;
    for (double x : v) e << FileNumber(f.conversion, x);
    e << YAML::EndSeq;
    return;
  }
  // a mesh's sections: the keys of the sections it holds, on the mesh's params
  Config mesh;
  mesh.gear = f.mesh(c, i);
  e << YAML::BeginMap;
  if (f.section_of == "(mesh)") {
    for (const char* section : {"stiffness", "transmission_error", "contact"}) {
      e << YAML::Key << section << YAML::Value << YAML::BeginMap;
      EmitKeys(e, mesh, for_hash, std::string(section) + ".");
      e << YAML::EndMap;
    }
  } else {
    EmitKeys(e, mesh, for_hash, f.section_of + ".");
  }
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
    // an element with mappings of its own (a planetary set) is a block, the rest one line each
    const bool block = std::any_of(key.fields.begin(), key.fields.end(),
                                   [](const Key& f) { return f.FieldName().find('.') != std::string::npos; });
    for (std::size_t i = 0; i < key.size(c); ++i) {
      // what a planetary set added is shown by the set (the hash takes both)
      if (key.generated && key.generated(c, i) && !for_hash) continue;
      if (!block) e << YAML::Flow;
      e << YAML::BeginMap;
      Writer inside(&e);  // a field in a mapping of the element ("planets.count")
      for (const auto& f : key.fields) {
        if (!f.Applies(c, i) || Unnamed(f, c, i)) continue;
        std::vector<std::string> parts;
        std::stringstream ss(f.FieldName());
        for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
        parts.pop_back();
        inside.Enter(parts);
        e << YAML::Key << f.Name() << YAML::Value;
        EmitField(e, f, c, i, for_hash);
      }
      inside.Close();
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

}  // namespace gearilc
