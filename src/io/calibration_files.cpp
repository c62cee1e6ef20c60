#include "gearilc/io/calibration_files.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gearilc/experiments/batch.hpp"

namespace gearilc::io {

namespace {

std::string Bits(const std::vector<double>& x) {
  return std::string(reinterpret_cast<const char*>(x.data()), x.size() * sizeof(double));
}

Json EvaluationJson(const Evaluation& e) {
  return Json{{"x", e.x}, {"failed", e.failed}, {"failure", e.failure}, {"simulated", e.simulated},
              {"residuals", e.residuals}, {"cost", e.cost}};
}

Evaluation EvaluationFrom(const Json& j) {
  Evaluation e;
  e.x = j.at("x").get<std::vector<double>>();
  e.failed = j.at("failed");
  e.failure = j.at("failure");
  e.simulated = j.at("simulated").get<std::vector<double>>();
  e.residuals = j.at("residuals").get<std::vector<double>>();
  e.cost = j.at("cost");
  return e;
}

// a double or null (an infinite std: the targets do not determine the parameter)
Json Finite(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

std::string CalibrationKey(const std::string& config_hash, const CalibrationSpec& spec, const std::string& version) {
  Json j = Json::array();
  for (const auto& p : spec.parameters) j.push_back({p.key, p.min, p.max, p.log});
  Json t = Json::array();
  for (const auto& g : spec.targets) t.push_back({g.case_name, g.metric, g.value, g.weight, g.relative, g.column, g.t_s, g.y});
  return "calibrate-" + config_hash + "-spec-" + Fnv1a(Json{{"p", j}, {"t", t}}.dump()) + "-gearsim-" + version;
}

EvaluationJournal::EvaluationJournal(std::string path, std::string key) : path_(std::move(path)), key_(std::move(key)) {
  std::ifstream in(path_, std::ios::binary);
  std::string line;
  bool first = true;
  std::streamoff good_end = 0;  // the end of the last whole, valid line
  // a line is whole when its newline was read: a kill mid-write leaves a cut last line
  while (in && std::getline(in, line)) {
    if (in.eof()) break;  // no newline: cut
    if (line.empty()) {
      good_end = in.tellg();
      continue;
    }
    Json j;
    try {
      j = Json::parse(line);
    } catch (const std::exception&) {
      break;  // a line cut by an interruption: what follows it is not trusted
    }
    if (first) {
      if (!j.is_object() || j.value("key", std::string()) != key_)
        throw BatchMismatch(path_ + " belongs to another calibration (" +
                            (j.is_object() ? j.value("key", std::string("?")) : std::string("?")) + ", expected " +
                            key_ + "): use a fresh output folder");
      first = false;
      good_end = in.tellg();
      continue;
    }
    try {
      const Evaluation e = EvaluationFrom(j);
      known_[Bits(e.x)] = e;
      ++loaded_;
    } catch (const std::exception&) {
      break;
    }
    good_end = in.tellg();
  }
  in.close();
  fresh_ = first;
  // what follows the last good line is dropped, so new records start on a line of their own
  std::error_code ec;
  if (!fresh_ && std::filesystem::exists(path_, ec) &&
      static_cast<std::streamoff>(std::filesystem::file_size(path_, ec)) > good_end) {
    std::fprintf(stderr, "gearsim: %s: dropping a cut or unreadable tail after %zu evaluations\n", path_.c_str(),
                 loaded_);
    std::filesystem::resize_file(path_, static_cast<std::uintmax_t>(good_end), ec);
    if (ec) throw std::runtime_error("cannot truncate " + path_ + ": " + ec.message());
  }
}

void EvaluationJournal::Open() {
  // the file is made with the first record, so a refused or empty fit writes nothing
  out_ = std::fopen(path_.c_str(), fresh_ ? "w" : "a");
  if (!out_) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  if (fresh_ && (std::fprintf(out_, "%s\n", Json{{"key", key_}}.dump().c_str()) < 0 || std::fflush(out_) != 0))
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
}

EvaluationJournal::~EvaluationJournal() {
  if (out_) std::fclose(out_);
}

std::optional<Evaluation> EvaluationJournal::Find(const std::vector<double>& x) {
  auto it = known_.find(Bits(x));
  if (it == known_.end()) return std::nullopt;
  return it->second;
}

void EvaluationJournal::Save(const Evaluation& e) {
  known_[Bits(e.x)] = e;
  if (!out_) Open();
  // one line per evaluation, flushed and synced: a kill loses at most the one running
  const std::string line = EvaluationJson(e).dump() + "\n";
  if (std::fputs(line.c_str(), out_) < 0 || std::fflush(out_) != 0)
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  (void)::fsync(::fileno(out_));
}

Json CalibrationSummary(const Json& header, const CalibrationSpec& spec, const CalibrationResult& r, double wall_s) {
  Json j = header;
  Json params = Json::object();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const auto& p = spec.parameters[i];
    params[p.key] = {{"value", r.best.x[i]},
                     {"initial", r.initial.x[i]},
                     {"std", Finite(r.std[i])},
                     {"identifiable", std::isfinite(r.std[i]) && r.std[i] <= p.max - p.min},
                     {"at_bound", static_cast<bool>(r.at_bound[i])},
                     {"min", p.min},
                     {"max", p.max},
                     {"scale", p.log ? "log" : "linear"}};
  }
  Json residuals = Json::array();
  for (std::size_t i = 0; i < spec.targets.size(); ++i) {
    const auto& t = spec.targets[i];
    Json row{{"target", t.Describe()}, {"case", t.case_name}, {"weight", t.weight}, {"relative", t.relative}};
    if (t.is_trace()) {
      row["trace"] = t.trace_file;
      row["column"] = t.column;
      row["initial_rms_difference"] = r.initial.failed ? Json(nullptr) : Json(r.initial.simulated[i]);
      row["rms_difference"] = r.best.failed ? Json(nullptr) : Json(r.best.simulated[i]);
    } else {
      row["metric"] = t.metric;
      row["value"] = t.value;
      row["initial"] = r.initial.failed ? Json(nullptr) : Json(r.initial.simulated[i]);
      row["simulated"] = r.best.failed ? Json(nullptr) : Json(r.best.simulated[i]);
    }
    row["residual"] = r.best.failed ? Json(nullptr) : Json(r.best.residuals[i]);
    residuals.push_back(row);
  }
  Json corr = Json::array();
  for (const auto& row : r.correlation) {
    Json c = Json::array();
    for (double v : row) c.push_back(Finite(v));
    corr.push_back(c);
  }
  Json names = Json::array();
  for (const auto& p : spec.parameters) names.push_back(p.key);
  j["calibration"] = {{"parameters", params},
                      {"residuals", residuals},
                      {"cost_initial", r.initial.cost},
                      {"cost", r.best.cost},
                      {"failed", r.best.failed},
                      {"evaluations", r.evaluations},
                      {"stages",
                       {{"global", {{"algorithm", "NLopt GN_CRS2_LM"}, {"evaluations", r.global_evaluations},
                                    {"result", r.global_result}}},
                        {"local", {{"algorithm", "NLopt LN_BOBYQA"}, {"evaluations", r.local_evaluations},
                                   {"result", r.local_result}}},
                        {"jacobian", {{"evaluations", r.jacobian_evaluations}}}}},
                      {"seed", spec.seed},
                      {"target_tolerance", spec.target_tolerance},
                      {"correlation", {{"keys", names}, {"matrix", corr}}},
                      {"warnings", r.warnings},
                      {"best_cost_history", r.best_cost_history}};
  // how this process got there, not what it found: a resumed fit differs from an
  // uninterrupted one only here and in the invocation
  j["timing"] = {{"wall_s", wall_s}, {"replayed_from_journal", r.replayed}};
  return j;
}

std::string CalibratedYaml(const Config& fitted, const CalibrationSpec& spec, const CalibrationResult& r) {
  std::vector<std::string> lines;
  {
    std::stringstream ss(ToYaml(fitted));
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
  }
  auto indent = [](const std::string& l) { return l.find_first_not_of(' '); };
  for (std::size_t p = 0; p < spec.parameters.size(); ++p) {
    const auto& q = spec.parameters[p];
    // walk the path: sections by indentation, a list element by its '- ' lines
    std::vector<std::string> parts;
    std::stringstream ps(q.key);
    for (std::string s; std::getline(ps, s, '.');) parts.push_back(s);
    std::size_t at = 0, level = 0;
    bool found = true;
    for (std::size_t k = 0; k < parts.size() && found; ++k) {
      std::string name = parts[k];
      long element = -1;
      if (const auto b = name.find('['); b != std::string::npos) {
        element = std::stol(name.substr(b + 1));
        name = name.substr(0, b);
      }
      found = false;
      for (std::size_t i = at; i < lines.size(); ++i) {
        if (indent(lines[i]) < level && i > at) break;
        if (indent(lines[i]) == level && lines[i].compare(level, name.size() + 1, name + ":") == 0) {
          at = i;
          found = true;
          break;
        }
      }
      if (found && element >= 0) {
        long seen = -1;
        found = false;
        for (std::size_t i = at + 1; i < lines.size() && indent(lines[i]) > level; ++i)
          if (lines[i].compare(indent(lines[i]), 2, "- ") == 0 && ++seen == element) {
            at = i;
            found = true;
            break;
          }
        break;  // the field is on the element's flow line
      }
      level += 2;
    }
    if (!found) continue;
    char buf[256];
    std::snprintf(buf, sizeof buf, "  # fitted by gearsim calibrate%s: bounds [%.6g, %.6g]%s, std %s, cost %.4g",
                  parts.back().find('[') == std::string::npos && q.key.find('[') != std::string::npos
                      ? (" (" + parts.back() + ")").c_str() : "",
                  q.min, q.max, q.log ? " log" : "", std::isfinite(r.std[p]) ? std::to_string(r.std[p]).c_str() : "unknown",
                  r.best.cost);
    lines[at] += buf;
  }
  std::string out = "# gearsim calibrate: this config with the fitted values (comments on their lines)\n";
  for (const auto& l : lines) out += l + "\n";
  return out;
}

}  // namespace gearilc::io
