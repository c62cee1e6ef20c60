#include "gearilc/io/targets.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "gearilc/config/key_table.hpp"
#include "gearilc/config/lexical.hpp"
#include "gearilc/config/reader.hpp"
#include "gearilc/config/table_file.hpp"
#include "gearilc/experiments/ablate.hpp"
#include "gearilc/integrate/signals.hpp"
#include "gearilc/io/keys.hpp"

namespace gearilc {

namespace {

using config::KeySpec;
using config::Kind;
using config::Origin;
using config::Range;
using config::Reading;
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

KeySpec Spec(const std::string& path, Kind kind, const std::string& doc, Range range = {}) {
  KeySpec k;
  k.path = path;
  k.kind = kind;
  k.doc = doc;
  k.range = range;
  return k;
}

// the targets file's key table, read by the config's reader (config/reader.hpp): its shape,
// each value's kind, syntax and range; what relates them is LoadCalibrationSpecFromString's
struct TargetsTable {
  KeySpec parameters = Spec("parameters", Kind::kList, "the config keys fitted, each within its bounds");
  KeySpec key = Spec("parameters[].key", Kind::kWord, "a numeric config key's path (a drivetrain mesh's too)");
  KeySpec min = Spec("parameters[].min", Kind::kNumber, "the lower bound, in the key's units");
  KeySpec max = Spec("parameters[].max", Kind::kNumber, "the upper bound, in the key's units");
  KeySpec scale = Spec("parameters[].scale", Kind::kChoice, "the search's scale (log needs min > 0)");
  KeySpec targets = Spec("targets", Kind::kList, "the figures fitted to");
  KeySpec target_case = Spec("targets[].case", Kind::kWord, "the ablation case the figure is of (default full)");
  KeySpec metric = Spec("targets[].metric", Kind::kWord, "a per-trial metric, a mesh's as <mesh>.<metric>");
  KeySpec value = Spec("targets[].value", Kind::kNumber, "the metric's measured value (its range by its nature)");
  KeySpec weight = Spec("targets[].weight", Kind::kNumber, "the residual's weight", Range{0.0, kInf, true, false});
  KeySpec relative = Spec("targets[].relative", Kind::kBoolean, "the residual relative to the value (default true)");
  KeySpec trace = Spec("targets[].trace", Kind::kPath, "a measured series, a CSV of t_s and the column");
  KeySpec column = Spec("targets[].column", Kind::kWord, "the trace column fitted to, a mesh's as <mesh>.<column>");
  KeySpec loss = Spec("targets[].loss", Kind::kChoice, "the series' loss");
  KeySpec seed = Spec("options.seed", Kind::kInteger, "the global stage's seed", Range{0.0, kInf});
  KeySpec global = Spec("options.global_evaluations", Kind::kInteger, "the global stage's budget", Range{0.0, kMaxEvaluations});
  KeySpec local = Spec("options.local_evaluations", Kind::kInteger, "the local stage's budget", Range{0.0, kMaxEvaluations});
  KeySpec tolerance = Spec("options.target_tolerance", Kind::kNumber, "the relative residual a fit must reach",
                           Range{0.0, kInf, true, false});
  config::Shape shape;

  TargetsTable() {
    scale.choices = {"linear", "log"};
    loss.choices = {"rms"};
    global.range_note = local.range_note = kEvaluationsNote;
    for (const KeySpec* k : {&parameters, &targets, &seed, &global, &local, &tolerance}) shape.Add(*k);
    for (const KeySpec* f : {&key, &min, &max, &scale}) shape.AddField(parameters, *f);
    for (const KeySpec* f : {&target_case, &metric, &value, &weight, &relative, &trace, &column, &loss})
      shape.AddField(targets, *f);
    shape.list_names_when_none_near = true;  // a few names a level: an unknown one lists them
  }
};

const TargetsTable& Table() {
  static const TargetsTable t;
  return t;
}

// the file read against the table: its shape checked and its values remembered with their
// positions; a second document is refused
Reading Scanned(const std::string& text, const std::string& source) {
  Reading r(source);
  const std::vector<YAML::Node> docs = config::ParseYamlDocuments(text, source);
  if (docs.size() > 1)
    r.Fail(Origin{docs[1].Mark(), ""}, "(top level)",
           "a second YAML document: a targets file is one document (remove the '---' and what follows)");
  const YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
  if (!root.IsMap()) throw ConfigError(source + ":1:1: (top level): expected parameters: and targets:");
  r.Remember("(top level)", Origin{root.Mark(), ""});
  r.Scan(Table().shape, root, "", "");
  return r;
}

const config::Key* NumericKey(const std::string& key) {
  return config::IsKeyPath(key) ? config::NumericKeyAt(key) : nullptr;
}

std::string WordAt(const Reading& r, const KeySpec& k, const std::string& path) {
  return std::get<std::string>(*r.Read(k, path));
}
double NumberAt(const Reading& r, const KeySpec& k, const std::string& path) {
  return std::get<double>(*r.Read(k, path));
}

const char* const kNoScale = "the target has no scale: ";

}  // namespace

CalibrationSpec LoadCalibrationSpecFromString(const std::string& text, const std::string& source) {
  const TargetsTable& T = Table();
  const Reading r = Scanned(text, source);
  auto fail = [&](const std::string& path, const std::string& msg) { r.Fail(r.OriginOf(path), path, msg); };
  // a list given: its place; one missing: the top of the file
  auto list_at = [&](const char* list) { return r.Has(list) ? std::string(list) : std::string("(top level)"); };
  auto size = [&](const char* list) { return r.Has(list) ? r.values.at(list).size() : 0; };
  if (size("parameters") == 0)
    r.Fail(r.OriginOf(list_at("parameters")), "parameters", "a non-empty list of {key, min, max[, scale]} is required");
  if (size("targets") == 0)
    r.Fail(r.OriginOf(list_at("targets")), "targets", "a non-empty list of targets is required");
  CalibrationSpec spec;
  std::set<std::string> keys;
  for (std::size_t i = 0; i < size("parameters"); ++i) {
    const std::string path = "parameters[" + std::to_string(i) + "]";
    if (!r.Has(path + ".key") || !r.Has(path + ".min") || !r.Has(path + ".max")) fail(path, "needs key, min and max");
    CalibrationParameter q;
    q.key = WordAt(r, T.key, path + ".key");
    const config::Key* key = NumericKey(q.key);
    if (!key)
      r.Fail(r.OriginOf(path + ".key"), path + ".key", "'" + Shorten(q.key) + "' is not a numeric config key (gearsim keys)");
    if (key->kind == config::Kind::kInteger)
      fail(path + ".key", q.key + " takes integers, and calibrate fits continuous keys: compare its values with "
                                  "gearsim sweep --values " + q.key + "=...");
    if (!keys.insert(q.key).second) fail(path + ".key", q.key + " is fitted twice");
    q.min = NumberAt(r, T.min, path + ".min");
    q.max = NumberAt(r, T.max, path + ".max");
    for (const char* side : {"min", "max"}) {
      const double bound = side[1] == 'i' ? q.min : q.max;
      if (auto bad = config::RangeProblem(*key, bound))
        fail(path + "." + side, "a bound outside the range of " + q.key + ": " + *bad);
    }
    if (!(q.max > q.min)) fail(path + ".max", "must exceed min");
    if (const auto s = r.Read(T.scale, path + ".scale")) {
      q.log = std::get<std::int64_t>(*s) == 1;
      if (q.log && !(q.min > 0)) fail(path + ".min", "a log scale needs min > 0");
    }
    spec.parameters.push_back(q);
  }
  const auto metrics = MetricNames();
  std::vector<std::string> case_names;
  for (const auto& c : AblationCases()) case_names.push_back(c.key);
  const std::vector<std::string> columns = TargetColumns();
  for (std::size_t i = 0; i < size("targets"); ++i) {
    const std::string path = "targets[" + std::to_string(i) + "]";
    auto has = [&](const char* field) { return r.Has(path + "." + field); };
    CalibrationTarget g;
    g.line = r.OriginOf(path).mark.line + 1;
    if (has("case")) {
      g.case_name = WordAt(r, T.target_case, path + ".case");
      if (std::find(case_names.begin(), case_names.end(), g.case_name) == case_names.end())
        fail(path + ".case", "'" + Shorten(g.case_name) + "' is not a case" + Suggest(g.case_name, case_names));
    }
    if (has("weight")) g.weight = NumberAt(r, T.weight, path + ".weight");
    if (const auto rel = r.Read(T.relative, path + ".relative")) g.relative = std::get<bool>(*rel);
    if (has("trace")) {
      if (has("metric") || has("value")) fail(path, "a trace target has trace, column and loss, not metric or value");
      if (!has("column")) fail(path, "a trace target needs its column");
      g.column = WordAt(r, T.column, path + ".column");
      if (!IsTargetColumn(g.column))
        fail(path + ".column", "'" + Shorten(g.column) + "' is not a trace column" + Suggest(g.column, columns));
      (void)r.Read(T.loss, path + ".loss");  // rms, the one loss
      namespace fs = std::filesystem;
      fs::path file(WordAt(r, T.trace, path + ".trace"));
      if (file.is_relative() && fs::exists(source)) file = fs::path(source).parent_path() / file;
      g.trace_file = file.string();
      if (!fs::is_regular_file(file)) fail(path + ".trace", "cannot open '" + g.trace_file + "'");
      const auto table = config::ReadCsv(g.trace_file, {"t_s", g.column}, path + ".trace");
      for (std::size_t k = 0; k < table.rows.size(); ++k) {
        if (k > 0 && !(table.rows[k][0] > table.rows[k - 1][0]))
          config::FailRow(table, TableProblem{k, 0, "t_s must increase strictly"}, path + ".trace");
        g.t_s.push_back(table.rows[k][0]);
        g.y.push_back(table.rows[k][1]);
      }
      if (g.relative && std::all_of(g.y.begin(), g.y.end(), [](double y) { return y == 0.0; }))
        fail(path + ".trace", std::string(kNoScale) + "its " + g.column + " is zero throughout, and a relative residual "
                              "divides by its RMS (relative: false fits the RMS difference itself)");
    } else {
      if (has("column") || has("loss"))
        fail(path + (has("column") ? ".column" : ".loss"), "column and loss belong to a trace target (one with trace:)");
      if (!has("metric") || !has("value")) fail(path, "a target needs metric and value (or trace and column)");
      g.metric = WordAt(r, T.metric, path + ".metric");
      const auto dot = g.metric.rfind('.');
      const std::string bare = dot == std::string::npos ? g.metric : g.metric.substr(dot + 1);
      // a mesh's name is names joined by dots (a planetary set's: ps1.sun_planet1)
      auto mesh_name = [](const std::string& m) {
        std::stringstream ss(m);
        std::string part;
        bool ok = !m.empty();
        while (std::getline(ss, part, '.')) ok = ok && config::IsKeyName(part);
        return ok && m.back() != '.';
      };
      if (dot != std::string::npos && !mesh_name(g.metric.substr(0, dot)))
        fail(path + ".metric", "'" + Shorten(g.metric) + "': a mesh's metric is <mesh name>.<metric>");
      if (std::find(metrics.begin(), metrics.end(), bare) == metrics.end())
        fail(path + ".metric", "'" + Shorten(g.metric) + "' is not a per-trial metric" + Suggest(bare, metrics));
      g.value = NumberAt(r, T.value, path + ".value");
      if (const MetricDescriptor* d = FindMetric(bare); d && !Range{0.0, d->max}.Contains(g.value))
        fail(path + ".value", Range{0.0, d->max}.Describe() + " (" + g.metric + " is " + d->nature + ")");
      if (g.relative && g.value == 0)
        fail(path + ".value", std::string(kNoScale) + "a relative residual divides by |value| (give a non-zero value, "
                              "or relative: false for an absolute residual)");
    }
    spec.targets.push_back(std::move(g));
  }
  // a seed >= 0, up to what the file's int64 can spell (2^63 - 1), as for the config's seeds
  if (const auto v = r.Read(T.seed, "options.seed")) spec.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(*v));
  if (const auto v = r.Read(T.global, "options.global_evaluations"))
    spec.global_evaluations = static_cast<long>(std::get<std::int64_t>(*v));
  if (const auto v = r.Read(T.local, "options.local_evaluations"))
    spec.local_evaluations = static_cast<long>(std::get<std::int64_t>(*v));
  if (const auto v = r.Read(T.tolerance, "options.target_tolerance")) spec.target_tolerance = std::get<double>(*v);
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
  // the parameters' positions in the file as loaded (none where it no longer reads)
  const Reading r = [&]() {
    try {
      return Scanned(text, source);
    } catch (const ConfigError&) {
      return Reading(source);
    }
  }();
  std::vector<double> x0;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const CalibrationParameter& p = spec.parameters[i];
    const std::string path = "parameters[" + std::to_string(i) + "]";
    const auto v = config::FileValue(base, p.key);
    if (!v) r.Fail(r.OriginOf(path + ".key"), path + ".key", p.key + " is not in the config (a list element that is not there?)");
    x0.push_back(std::clamp(*v, p.min, p.max));
    for (const char* side : {"min", "max"}) {
      try {
        (void)make(CalibrationOverrides(CalibrationSpec{{p}, {}}, {side[1] == 'i' ? p.min : p.max}));
      } catch (const ConfigError& e) {
        r.Fail(r.OriginOf(path + "." + side), path + "." + side, std::string("the config refuses this bound (") + e.what() + ")");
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
