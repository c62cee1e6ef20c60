#include "gearilc/io/sweep_folder.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "gearilc/experiments/batch.hpp"
#include "gearilc/io/batch_folder.hpp"
#include "gearilc/version.hpp"

namespace gearilc::io {

namespace fs = std::filesystem;

namespace {

const char* ContinuationName(Continuation c) {
  switch (c) {
    case Continuation::kNone: return "none";
    case Continuation::kUp: return "up";
    case Continuation::kDown: return "down";
    case Continuation::kBoth: return "both";
  }
  return "none";
}

Continuation ContinuationFrom(const std::string& s) {
  if (s == "up") return Continuation::kUp;
  if (s == "down") return Continuation::kDown;
  if (s == "both") return Continuation::kBoth;
  return Continuation::kNone;
}

// the window figures a sweep keeps of a trial, under their summary.json names, in the
// order of sweep.csv: the one list the journal, the summary and the CSV are written from
struct Figure {
  const char* name;
  double TrialMetrics::*number;  // or
  long TrialMetrics::*count;
};
const Figure kFigures[] = {
    {"dte_ac_rms_um", &TrialMetrics::dte_ac_rms_um, nullptr},
    {"mesh_force_ac_rms_kN", &TrialMetrics::mesh_force_ac_rms_kN, nullptr},
    {"dte_p2p_um", &TrialMetrics::dte_p2p_um, nullptr},
    {"mesh_force_p2p_kN", &TrialMetrics::mesh_force_p2p_kN, nullptr},
    {"mesh_force_peak_kN", &TrialMetrics::mesh_force_peak_kN, nullptr},
    {"contact_loss_pct", &TrialMetrics::contact_loss_pct, nullptr},
    {"reengagements", nullptr, &TrialMetrics::reengagements},
    {"impacts_in_window", nullptr, &TrialMetrics::impacts_in_window},
    {"impact_velocity_max_m_per_s", &TrialMetrics::impact_velocity_max_m_per_s, nullptr},
    {"impact_energy_max_J", &TrialMetrics::impact_energy_max_J, nullptr},
};

// the figures of a trial; a drivetrain's meshes as "meshes": [{name, figures...}]
Json FiguresJson(const TrialMetrics& m) {
  Json j = Json::object();
  for (const Figure& f : kFigures) {
    if (f.number) j[f.name] = m.*f.number;
    else j[f.name] = m.*f.count;
  }
  if (!m.meshes.empty()) {
    Json meshes = Json::array();
    for (const auto& mm : m.meshes) {
      Json one = FiguresJson(mm.metrics);
      one["name"] = mm.name;
      meshes.push_back(one);
    }
    j["meshes"] = meshes;
  }
  if (!m.load_sharing.empty()) {  // a planetary structure: per set (or carrier), as in a run's summary
    Json ls = Json::object();
    for (const auto& [set, factor] : m.load_sharing) ls[set] = factor;
    j["load_sharing_factor"] = ls;
  }
  return j;
}

TrialMetrics FiguresFrom(const Json& j) {
  TrialMetrics m;
  for (const Figure& f : kFigures) {
    if (f.number) j.at(f.name).get_to(m.*f.number);
    else j.at(f.name).get_to(m.*f.count);
  }
  if (j.contains("meshes"))
    for (const auto& one : j.at("meshes")) m.meshes.push_back({one.at("name").get<std::string>(), FiguresFrom(one)});
  if (j.contains("load_sharing_factor"))
    for (const auto& [set, factor] : j.at("load_sharing_factor").items()) m.load_sharing.emplace_back(set, factor.get<double>());
  return m;
}

Json PointJson(const SweepPoint& p, const SweepSpec& spec, bool for_summary) {
  Json values = Json::object();
  for (std::size_t i = 0; i < spec.axes.size(); ++i) values[spec.axes[i].key] = p.values[i];
  Json j{{"point", p.point}, {"branch", p.branch == 0 ? "none" : (p.branch == 1 ? "up" : "down")},
         {"values", values}, {"failed", p.failed}, {"failure", p.failure}, {"metrics", FiguresJson(p.metrics)},
         {"order_amplitudes",
          {{"mesh_orders", {1, 2, 3}},
           {"dte_um", std::vector<double>(p.dte_order_um.begin(), p.dte_order_um.end())},
           {"mesh_force_kN", std::vector<double>(p.force_order_kN.begin(), p.force_order_kN.end())}}}};
  if (spec.learning) {
    j["selected_trial"] = p.selected_trial;
    j["selected"] = FiguresJson(p.selected);
    j["dte_suppression_pct"] = p.dte_suppression_pct;
    j["force_suppression_pct"] = p.force_suppression_pct;
  }
  if (!for_summary) j["wall_s"] = p.wall_s;
  return j;
}

Json ReadSummary(const std::string& dir) {
  const std::string path = (fs::path(dir) / "summary.json").string();
  std::ifstream in(path);
  if (!in) throw BatchMismatch(path + ": no summary.json (not a sweep output folder, or its run did not finish)");
  try {
    return Json::parse(in);
  } catch (const std::exception& e) {
    throw BatchMismatch(path + ": not valid JSON (a truncated file?): " + e.what());
  }
}

}  // namespace

Json DesignToJson(const SensitivityDesign& d) {
  Json params = Json::array();
  for (const auto& p : d.params)
    params.push_back({{"key", p.key}, {"min", p.min}, {"max", p.max}, {"log", p.log}, {"integer", p.integer}});
  Json j{{"method", SensitivityMethodName(d.method)}, {"params", params}, {"samples", d.samples},
         {"rows", d.Rows()}, {"rows_per_block", d.RowsPerBlock()}, {"seed", d.seed},
         {"resamples", d.resamples}, {"conf_level", d.conf_level}};
  if (d.method == SensitivityMethod::kSobol) j["second_order"] = d.second_order;
  else j["levels"] = d.levels;
  return j;
}

SensitivityDesign DesignFromJson(const Json& j) {
  SensitivityDesign d;
  d.method = j.at("method").get<std::string>() == "morris" ? SensitivityMethod::kMorris : SensitivityMethod::kSobol;
  for (const auto& p : j.at("params"))
    d.params.push_back({p.at("key").get<std::string>(), p.at("min").get<double>(), p.at("max").get<double>(),
                        p.at("log").get<bool>(), p.at("integer").get<bool>()});
  d.samples = j.at("samples");
  d.seed = j.at("seed");
  d.resamples = j.at("resamples");
  d.conf_level = j.at("conf_level");
  if (d.method == SensitivityMethod::kSobol) d.second_order = j.at("second_order");
  else d.levels = j.at("levels");
  return d;
}

Json SweepSpecToJson(const SweepSpec& s) {
  Json axes = Json::array();
  for (const auto& a : s.axes) axes.push_back({{"key", a.key}, {"values", a.values}, {"integer", a.integer}});
  Json j{{"axes", axes}, {"learning", s.learning}, {"continuation", ContinuationName(s.continuation)}};
  if (s.design) j["design"] = DesignToJson(*s.design);
  return j;
}

SweepSpec SweepSpecFromJson(const Json& j) {
  SweepSpec s;
  for (const auto& a : j.at("axes"))
    s.axes.push_back({a.at("key").get<std::string>(), a.at("values").get<std::vector<double>>(), a.at("integer").get<bool>()});
  s.learning = j.at("learning");
  s.continuation = ContinuationFrom(j.at("continuation").get<std::string>());
  if (j.contains("design")) s.design = DesignFromJson(j.at("design"));
  return s;
}

// a journal record keeps every field of a point, its values by axis order
Json SweepItemToJson(const SweepItem& item) {
  Json pts = Json::array();
  for (const auto& p : item.points)
    pts.push_back({{"point", p.point}, {"branch", p.branch}, {"values", p.values}, {"failed", p.failed},
                   {"failure", p.failure}, {"metrics", FiguresJson(p.metrics)},
                   {"dte_order_um", std::vector<double>(p.dte_order_um.begin(), p.dte_order_um.end())},
                   {"force_order_kN", std::vector<double>(p.force_order_kN.begin(), p.force_order_kN.end())},
                   {"selected_trial", p.selected_trial}, {"selected", FiguresJson(p.selected)},
                   {"dte_suppression_pct", p.dte_suppression_pct}, {"force_suppression_pct", p.force_suppression_pct},
                   {"wall_s", p.wall_s}});
  return {{"item", item.index}, {"points", pts}};
}

SweepItem SweepItemFromJson(const Json& j) {
  SweepItem item;
  item.index = j.at("item");
  for (const auto& q : j.at("points")) {
    SweepPoint p;
    p.point = q.at("point");
    p.branch = q.at("branch");
    p.values = q.at("values").get<std::vector<double>>();
    p.failed = q.at("failed");
    p.failure = q.at("failure");
    p.metrics = FiguresFrom(q.at("metrics"));
    const auto d = q.at("dte_order_um").get<std::vector<double>>(), f = q.at("force_order_kN").get<std::vector<double>>();
    if (d.size() != kSweepOrders || f.size() != kSweepOrders) throw std::runtime_error("order amplitudes of another size");
    std::copy(d.begin(), d.end(), p.dte_order_um.begin());
    std::copy(f.begin(), f.end(), p.force_order_kN.begin());
    p.selected_trial = q.at("selected_trial");
    p.selected = FiguresFrom(q.at("selected"));
    p.dte_suppression_pct = q.at("dte_suppression_pct");
    p.force_suppression_pct = q.at("force_suppression_pct");
    p.wall_s = q.at("wall_s");
    item.points.push_back(std::move(p));
  }
  return item;
}

namespace {

// what decides the points' figures: the spec without a design's analysis settings (the
// bootstrap's resamples, confidence level and, for Sobol', seed), so a finished study can be
// analysed again with other ones from its journal
Json KeyJson(const SweepSpec& spec) {
  Json j = SweepSpecToJson(spec);
  if (j.contains("design")) {
    Json& d = j["design"];
    d.erase("resamples");
    d.erase("conf_level");
    if (d.at("method") == "sobol") d.erase("seed");
  }
  return j;
}

}  // namespace

std::string SweepKey(const std::string& config_hash, const SweepSpec& spec, const std::string& version) {
  return "sweep-" + config_hash + "-spec-" + Fnv1a(KeyJson(spec).dump()) + "-gearsim-" + version;
}

std::vector<SweepPoint> PointsOf(const std::vector<SweepItem>& items) {
  std::vector<SweepPoint> out;
  for (const auto& it : items)
    for (const auto& p : it.points) out.push_back(p);
  return out;
}

std::string SweepCsv(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  // the figures' columns are the outputs a sensitivity study analyses (counts print as whole
  // numbers: %.17g of a whole double has no point)
  const PointOutputs outputs = OutputsOf(spec, points);
  const bool branches = spec.continuation != Continuation::kNone;
  std::string csv = "point";
  if (branches) csv += ",branch";
  for (const auto& a : spec.axes) csv += "," + a.key;
  for (const auto& name : outputs.names) csv += "," + name;
  csv += ",failure\n";
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.17g", v);
    return std::string(buf);
  };
  for (std::size_t q = 0; q < points.size(); ++q) {
    const SweepPoint& p = points[q];
    std::string row = std::to_string(p.point);
    if (branches) row += p.branch == 1 ? ",up" : ",down";
    for (double v : p.values) row += num(v);
    for (const auto& column : outputs.values) row += num(column[q]);
    std::string quoted;
    if (p.failed) {
      quoted = "\"";
      for (char ch : p.failure) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      quoted += "\"";
    }
    csv += row + "," + quoted + "\n";
  }
  return csv;
}

Json SweepSummary(const Json& header, const SweepSpec& spec, const std::string& shard,
                  const std::vector<SweepPoint>& points, double wall_s) {
  Json j = header;
  Json s = SweepSpecToJson(spec);
  s["points_requested"] = spec.Points();
  s["items"] = spec.Items();
  if (!shard.empty()) s["shard"] = shard;
  j["sweep"] = s;
  long failed = 0;
  Json pts = Json::array();
  for (const auto& p : points) {
    failed += p.failed ? 1 : 0;
    pts.push_back(PointJson(p, spec, true));
  }
  j["points_completed"] = static_cast<long>(points.size()) - failed;
  j["points_failed"] = failed;
  j["wall_s"] = wall_s;
  j["points"] = pts;
  return j;
}

SweepJournal::SweepJournal(std::string dir, std::string key) : dir_(std::move(dir)), key_(std::move(key)) {
  fs::create_directories(fs::path(dir_) / "items");
}

std::vector<SweepItem> SweepJournal::Load() {
  std::vector<SweepItem> out;
  for (const auto& j : ReadJsonJournal(dir_, "items", key_, Corrupt::kSkip, [](const Json& r) { (void)SweepItemFromJson(r); }))
    out.push_back(SweepItemFromJson(j));
  return out;
}

void SweepJournal::Save(const SweepItem& item) {
  WriteJsonJournalEntry(dir_, "items", item.index, key_, SweepItemToJson(item));
}

bool IsSweepFolder(const std::string& dir) {
  std::ifstream in((fs::path(dir) / "summary.json").string());
  if (!in) return fs::exists(fs::path(dir) / "items");
  try {
    const std::string c = Json::parse(in).value("command", std::string());
    return c == "sweep" || c == "sensitivity";
  } catch (const std::exception&) {
    return false;
  }
}

MergedSweep MergeSweepFolders(const std::vector<std::string>& dirs, const Invocation& inv) {
  if (dirs.empty()) throw BatchMismatch("merge: no folders given");
  const Json first = ReadSummary(dirs.front());
  const SweepSpec spec = SweepSpecFromJson(first.at("sweep"));
  const std::string hash = first.at("config_hash"), version = first.at("gearsim_version");
  const std::string key = SweepKey(hash, spec, version);
  std::map<long, SweepItem> all;
  for (const auto& dir : dirs) {
    const Json s = ReadSummary(dir);
    if (s.value("command", std::string()) != first.value("command", std::string()))
      throw BatchMismatch(dir + ": the summary of a '" + s.value("command", std::string("?")) + "' folder, not of a " +
                          first.value("command", std::string("sweep")));
    if (s.at("config_hash") != hash || s.at("gearsim_version") != version ||
        KeyJson(SweepSpecFromJson(s.at("sweep"))).dump() != KeyJson(spec).dump())
      throw BatchMismatch(dir + ": the config hash, the sweep or the gearsim version differs from " + dirs.front() +
                          " (another sweep)");
    for (const auto& j : ReadJsonJournal(dir, "items", key, Corrupt::kFail, [](const Json& r) { (void)SweepItemFromJson(r); })) {
      SweepItem item = SweepItemFromJson(j);
      auto content = [](const SweepItem& it) {
        Json x = SweepItemToJson(it);
        for (auto& p : x["points"]) p.erase("wall_s");
        return x.dump();
      };
      auto [it, fresh] = all.emplace(item.index, item);
      if (!fresh && content(it->second) != content(item))
        throw BatchMismatch(dir + ": item " + std::to_string(item.index) + " differs between folders");
    }
  }
  std::vector<SweepItem> items;
  std::string missing;
  double wall = 0.0;
  for (long i = 0; i < spec.Items(); ++i) {
    auto it = all.find(i);
    if (it == all.end()) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    else items.push_back(it->second);
  }
  if (!missing.empty()) throw BatchMismatch("merge: sweep items missing from the folders: " + missing);
  for (const auto& it : items)
    for (const auto& p : it.points) wall += p.wall_s;
  Json header = first;
  for (const char* k : {"sweep", "points", "points_completed", "points_failed", "wall_s"}) header.erase(k);
  header["invocation"] = SummaryHeader(Invocation{first.value("command", std::string("sweep")), inv.argv}, "", "", {}).at("invocation");
  MergedSweep m;
  const auto points = PointsOf(items);
  m.summary = SweepSummary(header, spec, "", points, wall);
  m.csv = SweepCsv(spec, points);
  m.key = key;
  m.items = std::move(items);
  return m;
}

}  // namespace gearilc::io
