#include "gearilc/io/targets.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "gearilc/io/config.hpp"
#include "gearilc/io/keys.hpp"
#include "gearilc/config/lexical.hpp"
#include "gearilc/config/table_file.hpp"
#include "gearilc/config/reader.hpp"
#include "gearilc/experiments/ablate.hpp"
#include "gearilc/integrate/signals.hpp"

namespace gearilc {

namespace {

using config::DescribeYamlNode;
using config::Range;
using config::Shorten;

constexpr double kInf = std::numeric_limits<double>::infinity();

// an evaluation budget: 0 is the default (30 global, 60 local per parameter); a sanity bound
// above, as the config's keys have: a million evaluations of at least one trial each is
// days to weeks of computing, the journal keeps a line and the result a cost per evaluation,
// and NLopt counts them in an int
constexpr double kMaxEvaluations = 1e6;
const char* const kEvaluationsNote =
    "0: the default, 30 global and 60 local per parameter; a sanity bound: a million evaluations of at least "
    "one trial each is days of computing, and NLopt counts them in an int";

std::string List(const std::vector<std::string>& words) {
  std::string list;
  for (const auto& w : words) list += (list.empty() ? "" : ", ") + w;
  return list;
}

// " (did you mean 'x'?)" for a near name, else " (expected one of a, b, c)"
std::string Suggest(const std::string& word, const std::vector<std::string>& known) {
  const std::string best = config::NearestWord(word, known);
  if (!best.empty()) return " (did you mean '" + best + "'?)";
  return " (expected one of " + List(known) + ")";
}

// the config reader's rules for the targets file's values; every failure is one line
// `file:line:col: key.path: what is wrong`
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& path, const std::string& msg) const {
    const YAML::Mark m = at.Mark();
    throw ConfigError(source_ + ":" + std::to_string(m.line >= 0 ? m.line + 1 : 1) + ":" +
                      std::to_string(m.column >= 0 ? m.column + 1 : 1) + ": " + path + ": " + msg);
  }
  // a mapping of plain key names, each given once, each one of those allowed; prefix is the
  // mapping's path ("" at the top level)
  void Fields(const YAML::Node& n, const std::string& prefix, const std::vector<std::string>& allowed) const {
    const std::string path = prefix.empty() ? "(top level)" : prefix;
    if (!n.IsMap()) Fail(n, path, "expected a mapping, got " + DescribeYamlNode(n));
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) Fail(kv.first, path, "a key must be a plain word, got " + DescribeYamlNode(kv.first));
      const std::string k = kv.first.Scalar();
      if (!config::IsKeyName(k))
        Fail(kv.first, path, DescribeYamlNode(kv.first) + " is not a key (a key is letters, digits and _)");
      const std::string child = prefix.empty() ? k : prefix + "." + k;
      if (auto s = seen.find(k); s != seen.end())
        Fail(kv.first, child, "given twice (first at line " + std::to_string(s->second.line + 1) + ")");
      seen[k] = kv.first.Mark();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        Fail(kv.first, child, "unknown key" + Suggest(k, allowed));
    }
  }
  double Number(const YAML::Node& n, const std::string& path) const {
    return config::ReadYamlNumber(n, [&](const std::string& m) { Fail(n, path, m); });
  }
  // a number in a range, refused in the range's words (and why, when note is given)
  double Number(const YAML::Node& n, const std::string& path, const Range& range, const std::string& note = "") const {
    const double v = Number(n, path);
    if (!range.Contains(v)) Fail(n, path, range.Describe() + (note.empty() ? "" : " (" + note + ")"));
    return v;
  }
  std::int64_t Integer(const YAML::Node& n, const std::string& path, const Range& range,
                       const std::string& note = "") const {
    const std::int64_t v = config::ReadYamlInteger(n, [&](const std::string& m) { Fail(n, path, m); });
    if (!range.Contains(static_cast<double>(v))) Fail(n, path, range.Describe() + (note.empty() ? "" : " (" + note + ")"));
    return v;
  }
  bool Boolean(const YAML::Node& n, const std::string& path) const {
    return config::ReadYamlBoolean(n, [&](const std::string& m) { Fail(n, path, m); });
  }
  std::string Word(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) Fail(n, path, "expected a word, got " + DescribeYamlNode(n));
    return n.Scalar();
  }

 private:
  std::string source_;
};

// the key a parameter fits: a numeric key path the table knows ("stiffness.harmonics[1].phase_rad"
// included), or nullptr
const config::Key* NumericKey(const std::string& key) {
  return config::IsKeyPath(key) ? config::NumericKeyAt(key) : nullptr;
}

// the one document of a targets file
YAML::Node ParseTargets(const std::string& text, const std::string& source) {
  const Reader r(source);
  const std::vector<YAML::Node> docs = config::ParseYamlDocuments(text, source);
  if (docs.size() > 1)
    r.Fail(docs[1], "(top level)",
           "a second YAML document: a targets file is one document (remove the '---' and what follows)");
  return docs.empty() ? YAML::Node() : docs.front();
}

const char* const kNoScale = "the target has no scale: ";

}  // namespace

CalibrationSpec LoadCalibrationSpecFromString(const std::string& text, const std::string& source) {
  const Reader r(source);
  const YAML::Node root = ParseTargets(text, source);
  if (!root.IsMap()) throw ConfigError(source + ":1:1: (top level): expected parameters: and targets:");
  r.Fields(root, "", {"parameters", "targets", "options"});
  CalibrationSpec spec;
  const YAML::Node ps = root["parameters"], ts = root["targets"];
  if (!ps || !ps.IsSequence() || ps.size() == 0)
    r.Fail(ps ? ps : root, "parameters", "a non-empty list of {key, min, max[, scale]} is required");
  if (!ts || !ts.IsSequence() || ts.size() == 0)
    r.Fail(ts ? ts : root, "targets", "a non-empty list of targets is required");
  std::set<std::string> keys;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::string path = "parameters[" + std::to_string(i) + "]";
    const YAML::Node p = ps[i];
    r.Fields(p, path, {"key", "min", "max", "scale"});
    if (!p["key"] || !p["min"] || !p["max"]) r.Fail(p, path, "needs key, min and max");
    CalibrationParameter q;
    q.key = r.Word(p["key"], path + ".key");
    const config::Key* key = NumericKey(q.key);
    if (!key)
      r.Fail(p["key"], path + ".key", "'" + Shorten(q.key) + "' is not a numeric config key (gearsim keys)");
    // the search moves continuously: an integer key would be handed 3.7 and every evaluation fail
    if (key->kind == config::Kind::kInteger)
      r.Fail(p["key"], path + ".key", q.key + " takes integers, and calibrate fits continuous keys: compare its "
             "values with gearsim sweep --values " + q.key + "=...");
    if (!keys.insert(q.key).second) r.Fail(p["key"], path + ".key", q.key + " is fitted twice");
    q.min = r.Number(p["min"], path + ".min");
    q.max = r.Number(p["max"], path + ".max");
    // each bound inside the key's own range (what relates keys is checked against the config: CalibrationStart)
    for (const char* side : {"min", "max"}) {
      const double bound = side[1] == 'i' ? q.min : q.max;
      if (auto bad = config::RangeProblem(*key, bound))
        r.Fail(p[side], path + "." + side, "a bound outside the range of " + q.key + ": " + *bad);
    }
    if (!(q.max > q.min)) r.Fail(p["max"], path + ".max", "must exceed min");
    if (p["scale"]) {
      const std::string s = r.Word(p["scale"], path + ".scale");
      if (s != "log" && s != "linear") r.Fail(p["scale"], path + ".scale", "expected log or linear, got " + DescribeYamlNode(p["scale"]));
      q.log = s == "log";
      if (q.log && !(q.min > 0)) r.Fail(p["min"], path + ".min", "a log scale needs min > 0");
    }
    spec.parameters.push_back(q);
  }
  const auto metrics = MetricNames();
  std::vector<std::string> case_names;
  for (const auto& c : AblationCases()) case_names.push_back(c.key);
  // any real trace column (integrate/signals.hpp), a drivetrain mesh's as "<mesh>.<column>"
  const std::vector<std::string> columns = TargetColumns();
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const std::string path = "targets[" + std::to_string(i) + "]";
    const YAML::Node t = ts[i];
    r.Fields(t, path, {"case", "metric", "value", "weight", "relative", "trace", "column", "loss"});
    CalibrationTarget g;
    g.line = t.Mark().line + 1;
    if (t["case"]) {
      g.case_name = r.Word(t["case"], path + ".case");
      if (std::find(case_names.begin(), case_names.end(), g.case_name) == case_names.end())
        r.Fail(t["case"], path + ".case", "'" + Shorten(g.case_name) + "' is not a case" + Suggest(g.case_name, case_names));
    }
    if (t["weight"]) g.weight = r.Number(t["weight"], path + ".weight", Range{0.0, kInf, true, false});
    if (t["relative"]) g.relative = r.Boolean(t["relative"], path + ".relative");
    if (t["trace"]) {
      if (t["metric"] || t["value"]) r.Fail(t, path, "a trace target has trace, column and loss, not metric or value");
      if (!t["column"]) r.Fail(t, path, "a trace target needs its column");
      g.column = r.Word(t["column"], path + ".column");
      if (!IsTargetColumn(g.column))
        r.Fail(t["column"], path + ".column", "'" + Shorten(g.column) + "' is not a trace column" + Suggest(g.column, columns));
      if (t["loss"] && r.Word(t["loss"], path + ".loss") != "rms")
        r.Fail(t["loss"], path + ".loss", "expected rms, got " + DescribeYamlNode(t["loss"]));
      namespace fs = std::filesystem;
      fs::path file(r.Word(t["trace"], path + ".trace"));
      if (file.is_relative() && fs::exists(source)) file = fs::path(source).parent_path() / file;
      g.trace_file = file.string();
      if (!fs::is_regular_file(file)) r.Fail(t["trace"], path + ".trace", "cannot open '" + g.trace_file + "'");
      const auto table = config::ReadCsv(g.trace_file, {"t_s", g.column}, path + ".trace");
      for (std::size_t k = 0; k < table.rows.size(); ++k) {
        if (k > 0 && !(table.rows[k][0] > table.rows[k - 1][0]))
          config::FailRow(table, TableProblem{k, 0, "t_s must increase strictly"}, path + ".trace");
        g.t_s.push_back(table.rows[k][0]);
        g.y.push_back(table.rows[k][1]);
      }
      // the relative residual divides by the measured series' RMS
      if (g.relative && std::all_of(g.y.begin(), g.y.end(), [](double y) { return y == 0.0; }))
        r.Fail(t["trace"], path + ".trace",
               std::string(kNoScale) + "its " + g.column + " is zero throughout, and a relative residual divides by "
               "its RMS (relative: false fits the RMS difference itself)");
    } else {
      if (t["column"] || t["loss"])
        r.Fail(t["column"] ? t["column"] : t["loss"], path + (t["column"] ? ".column" : ".loss"),
               "column and loss belong to a trace target (one with trace:)");
      if (!t["metric"] || !t["value"]) r.Fail(t, path, "a target needs metric and value (or trace and column)");
      g.metric = r.Word(t["metric"], path + ".metric");
      // a drivetrain mesh's metric is "<mesh>.<metric>" (the mesh is checked against the config)
      const auto dot = g.metric.find('.');
      const std::string bare = dot == std::string::npos ? g.metric : g.metric.substr(dot + 1);
      if (dot != std::string::npos && !config::IsKeyName(g.metric.substr(0, dot)))
        r.Fail(t["metric"], path + ".metric", "'" + Shorten(g.metric) + "': a mesh's metric is <mesh name>.<metric>");
      if (std::find(metrics.begin(), metrics.end(), bare) == metrics.end())
        r.Fail(t["metric"], path + ".metric", "'" + Shorten(g.metric) + "' is not a per-trial metric" + Suggest(bare, metrics));
      g.value = r.Number(t["value"], path + ".value");
      // what a metric is by nature bounds its value: none is negative, a percentage is at most 100
      if (const MetricDescriptor* d = FindMetric(bare); d && !Range{0.0, d->max}.Contains(g.value))
        r.Fail(t["value"], path + ".value", Range{0.0, d->max}.Describe() + " (" + g.metric + " is " + d->nature + ")");
      if (g.relative && g.value == 0)
        r.Fail(t["value"], path + ".value",
               std::string(kNoScale) + "a relative residual divides by |value| (give a non-zero value, or "
               "relative: false for an absolute residual)");
    }
    spec.targets.push_back(std::move(g));
  }
  if (const YAML::Node o = root["options"]) {
    r.Fields(o, "options", {"seed", "global_evaluations", "local_evaluations", "target_tolerance"});
    // a seed >= 0, up to what the file's int64 can spell (2^63 - 1), as for the config's seeds
    if (o["seed"]) spec.seed = static_cast<std::uint64_t>(r.Integer(o["seed"], "options.seed", Range{0.0, kInf}));
    for (const char* name : {"global_evaluations", "local_evaluations"})
      if (o[name]) {
        const long n = static_cast<long>(
            r.Integer(o[name], std::string("options.") + name, Range{0.0, kMaxEvaluations}, kEvaluationsNote));
        (name[0] == 'g' ? spec.global_evaluations : spec.local_evaluations) = n;
      }
    if (o["target_tolerance"])
      spec.target_tolerance = r.Number(o["target_tolerance"], "options.target_tolerance", Range{0.0, kInf, true, false});
  }
  return spec;
}

CalibrationSpec LoadCalibrationSpec(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the targets file");
  std::stringstream ss;
  ss << in.rdbuf();
  return LoadCalibrationSpecFromString(ss.str(), path);
}

std::vector<double> CalibrationStartFromString(const CalibrationSpec& spec, const Config& base, const ProblemMaker& make,
                                               const std::string& text, const std::string& source) {
  const Reader r(source);
  // the parameters' nodes, for their positions (the file as loaded; 1:1 where a node is not there)
  const YAML::Node ps = [&]() {
    try {
      const YAML::Node root = ParseTargets(text, source);
      if (root.IsMap() && root["parameters"] && root["parameters"].IsSequence()) return YAML::Node(root["parameters"]);
    } catch (const ConfigError&) {
    }
    return YAML::Node();
  }();
  auto at = [&](std::size_t i, const char* field) {
    if (i < ps.size() && ps[i].IsMap() && ps[i][field]) return YAML::Node(ps[i][field]);
    return YAML::Node();
  };
  std::vector<double> x0;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const CalibrationParameter& p = spec.parameters[i];
    const std::string path = "parameters[" + std::to_string(i) + "]";
    const auto v = config::FileValue(base, p.key);
    if (!v) r.Fail(at(i, "key"), path + ".key", p.key + " is not in the config (a list element that is not there?)");
    x0.push_back(std::clamp(*v, p.min, p.max));
    for (const char* side : {"min", "max"}) {
      try {
        (void)make(CalibrationOverrides(CalibrationSpec{{p}, {}}, {side[1] == 'i' ? p.min : p.max}));
      } catch (const ConfigError& e) {
        r.Fail(at(i, side), path + "." + side, std::string("the config refuses this bound (") + e.what() + ")");
      }
    }
  }
  return x0;
}

std::vector<double> CalibrationStart(const CalibrationSpec& spec, const Config& base, const ProblemMaker& make,
                                     const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  if (in) ss << in.rdbuf();
  return CalibrationStartFromString(spec, base, make, ss.str(), path);
}

}  // namespace gearilc
