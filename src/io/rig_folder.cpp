#include "gearilc/io/rig_folder.hpp"

// GCC 12 warns -Wrestrict inside std::string concatenation at -O2 (a known false positive,
// GCC bug 105329); the strings built here are ordinary
#pragma GCC diagnostic ignored "-Wrestrict"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gearilc/config/error.hpp"
#include "gearilc/config/table_file.hpp"
#include "gearilc/io/output_stage.hpp"

namespace gearilc::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kJournal = "trials.jsonl";

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// the header's column names, read as ReadCsv reads them (so a force column is never missed)
std::vector<std::string> Header(const std::string& path) {
  std::vector<std::string> cols = config::CsvHeader(path, "--measured");
  if (cols.empty()) throw ConfigError(path + ":1:1: the measured record is empty (expected the header t_s,dte_um)");
  return cols;
}

}  // namespace

std::string RigInputCsv(const learner::Signals& u, const std::vector<std::string>& columns, double fs) {
  std::string csv = "t_s";
  for (const auto& c : columns) csv += "," + c;
  csv += "\n";
  const std::size_t n = u.empty() ? 0 : u[0].size();
  for (std::size_t k = 0; k < n; ++k) {
    csv += Num(static_cast<double>(k) / fs);
    for (const auto& col : u) csv += "," + Num(col[k]);
    csv += "\n";
  }
  return csv;
}

namespace {
std::string Prefix(const std::string& mesh) { return mesh.empty() ? "" : mesh + "."; }
}  // namespace

std::string RigRecordCsv(const RigRecord& r, const std::vector<std::string>& meshes, double fs) {
  std::string csv = "t_s";
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    csv += "," + Prefix(meshes[m]) + "dte_um";
    if (!r.meshes[m].force_kN.empty()) csv += "," + Prefix(meshes[m]) + "mesh_force_kN";
  }
  csv += "\n";
  const std::size_t n = r.meshes.empty() ? 0 : r.meshes[0].dte_um.size();
  for (std::size_t k = 0; k < n; ++k) {
    csv += Num(static_cast<double>(k) / fs);
    for (const auto& m : r.meshes) {
      csv += "," + Num(m.dte_um[k]);
      if (!m.force_kN.empty()) csv += "," + Num(m.force_kN[k]);
    }
    csv += "\n";
  }
  return csv;
}

RigRecord ReadRigRecord(const std::string& path, std::size_t n, double fs, const std::vector<std::string>& meshes,
                        std::string* warning) {
  const auto header = Header(path);
  auto has = [&](const std::string& c) { return std::find(header.begin(), header.end(), c) != header.end(); };
  // the columns asked for, and where each mesh's are among them (-1: no force column)
  std::vector<std::string> cols = {"t_s"};
  std::vector<int> dte_col, force_col;
  for (const auto& m : meshes) {
    dte_col.push_back(static_cast<int>(cols.size()));
    cols.push_back(Prefix(m) + "dte_um");
    force_col.push_back(has(Prefix(m) + "mesh_force_kN") ? static_cast<int>(cols.size()) : -1);
    if (force_col.back() >= 0) cols.push_back(Prefix(m) + "mesh_force_kN");
  }
  const config::CsvTable t = config::ReadCsv(path, cols, "--measured");
  auto at = [&](std::size_t row, std::size_t col) {
    return path + ":" + std::to_string(t.lines[row]) + ":" + std::to_string(t.at[row][col]) + ": --measured: ";
  };
  if (t.rows.size() < 2) throw ConfigError(path + ": --measured: " + std::to_string(t.rows.size()) + " rows; a record needs the grid's " + std::to_string(n));
  for (std::size_t i = 1; i < t.rows.size(); ++i)
    if (!(t.rows[i][0] > t.rows[i - 1][0])) throw ConfigError(at(i, 0) + "t_s must increase (" + Num(t.rows[i][0]) + " after " + Num(t.rows[i - 1][0]) + ")");
  const double horizon = static_cast<double>(n - 1) / fs, half = 0.5 / fs;
  RigRecord r;
  r.meshes.resize(meshes.size());
  // on the grid: as many rows, each at k / fs within a thousandth of a sample
  bool on_grid = t.rows.size() == n;
  for (std::size_t k = 0; on_grid && k < n; ++k) on_grid = std::fabs(t.rows[k][0] - static_cast<double>(k) / fs) <= 1e-3 / fs;
  if (on_grid) {
    for (const auto& row : t.rows)
      for (std::size_t m = 0; m < meshes.size(); ++m) {
        r.meshes[m].dte_um.push_back(row[static_cast<std::size_t>(dte_col[m])]);
        if (force_col[m] >= 0) r.meshes[m].force_kN.push_back(row[static_cast<std::size_t>(force_col[m])]);
      }
    return r;
  }
  if (t.rows.front()[0] > half || t.rows.back()[0] < horizon - half)
    throw ConfigError(path + ": --measured: the record spans " + Num(t.rows.front()[0]) + " .. " + Num(t.rows.back()[0]) +
                      " s; the learning grid is 0 .. " + Num(horizon) + " s");
  // linear interpolation onto the grid, the ends held
  std::size_t i = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = static_cast<double>(k) / fs;
    while (i + 2 < t.rows.size() && t.rows[i + 1][0] < tk) ++i;
    const auto& a = t.rows[i];
    const auto& b = t.rows[i + 1];
    const double w = std::clamp((tk - a[0]) / (b[0] - a[0]), 0.0, 1.0);
    auto lerp = [&](int c) { return a[static_cast<std::size_t>(c)] + w * (b[static_cast<std::size_t>(c)] - a[static_cast<std::size_t>(c)]); };
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      r.meshes[m].dte_um.push_back(lerp(dte_col[m]));
      if (force_col[m] >= 0) r.meshes[m].force_kN.push_back(lerp(force_col[m]));
    }
  }
  if (warning) {
    const double rate = static_cast<double>(t.rows.size() - 1) / (t.rows.back()[0] - t.rows.front()[0]);
    *warning = path + ": " + std::to_string(t.rows.size()) + " rows at about " + Num(std::round(rate)) +
               " Hz resampled onto the learning grid (" + std::to_string(n) + " samples at " + Num(fs) +
               " Hz) by linear interpolation";
  }
  return r;
}

namespace {

// one mesh's measures from an object; where: the key path for errors ("" or "<mesh>.")
RigMeasures MeasuresFrom(const Json& j, const std::string& path, const std::string& where) {
  const std::string expected = "{contact_loss_pct, reengagements, mesh_force_peak_kN}";
  if (!j.is_object()) throw ConfigError(path + ": --measures: " + (where.empty() ? "" : where + ": ") + "expected an object " + expected);
  for (const auto& [k, v] : j.items())
    if (k != "contact_loss_pct" && k != "reengagements" && k != "mesh_force_peak_kN")
      throw ConfigError(path + ": --measures: " + where + k + ": not a measure (contact_loss_pct, reengagements, mesh_force_peak_kN)");
  auto number = [&](const char* k) {
    if (!j.contains(k) || !j.at(k).is_number()) throw ConfigError(path + ": --measures: " + where + k + ": missing, or not a number");
    const double v = j.at(k).get<double>();
    if (!std::isfinite(v) || v < 0) throw ConfigError(path + ": --measures: " + where + k + ": must be a finite number >= 0");
    return v;
  };
  RigMeasures m;
  m.contact_loss_pct = number("contact_loss_pct");
  if (m.contact_loss_pct > 100) throw ConfigError(path + ": --measures: " + where + "contact_loss_pct: a percentage, at most 100");
  const double re = number("reengagements");
  if (re != std::floor(re) || re > 1e15) throw ConfigError(path + ": --measures: " + where + "reengagements: a whole count");
  m.reengagements = static_cast<long>(re);
  m.mesh_force_peak_kN = number("mesh_force_peak_kN");
  return m;
}

Json MeasuresJson(const RigMeasures& m) {
  return {{"contact_loss_pct", m.contact_loss_pct}, {"reengagements", m.reengagements},
          {"mesh_force_peak_kN", m.mesh_force_peak_kN}};
}

Json MetricsJsonOf(const TrialMetrics& x) {
  return {{"dte_ac_rms_um", x.dte_ac_rms_um}, {"mesh_force_ac_rms_kN", x.mesh_force_ac_rms_kN},
          {"dte_p2p_um", x.dte_p2p_um}, {"mesh_force_p2p_kN", x.mesh_force_p2p_kN},
          {"mesh_force_peak_kN", x.mesh_force_peak_kN}, {"contact_loss_pct", x.contact_loss_pct},
          {"reengagements", x.reengagements}};
}

}  // namespace

std::vector<RigMeasures> ReadRigMeasures(const std::string& path, const std::vector<std::string>& meshes) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the measures: " + std::strerror(errno));
  Json j;
  try {
    j = Json::parse(in);
  } catch (const std::exception& e) {
    throw ConfigError(path + ": --measures: not valid JSON: " + e.what());
  }
  if (meshes.size() == 1 && meshes[0].empty()) return {MeasuresFrom(j, path, "")};
  // several meshes: one object per mesh, by name
  std::string names;
  for (const auto& m : meshes) names += (names.empty() ? "" : ", ") + m;
  if (!j.is_object()) throw ConfigError(path + ": --measures: expected an object with one entry per mesh (" + names + ")");
  for (const auto& [k, v] : j.items())
    if (std::find(meshes.begin(), meshes.end(), k) == meshes.end())
      throw ConfigError(path + ": --measures: " + k + ": not a mesh of the config (" + names + ")");
  std::vector<RigMeasures> out;
  for (const auto& m : meshes) {
    if (!j.contains(m)) throw ConfigError(path + ": --measures: " + m + ": missing (every mesh's measures, or none)");
    out.push_back(MeasuresFrom(j.at(m), path, m + "."));
  }
  return out;
}

Json RigTrialJson(const RigTrial& t, const std::vector<RigMeasures>& m, const std::vector<std::string>& meshes,
                  const std::string& record, const std::string& next_fnv) {
  const bool one = meshes.size() == 1 && meshes[0].empty();
  Json force = Json::object(), given = Json::object(), per_mesh = Json::object();
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    const char* f = t.force_measured[k] ? "measured" : "estimated";
    if (one) force = f;
    else force[meshes[k]] = f;
    if (!m.empty()) {
      if (one) given = MeasuresJson(m[k]);
      else given[meshes[k]] = MeasuresJson(m[k]);
    }
    if (!one) per_mesh[meshes[k]] = MetricsJsonOf(t.metrics.meshes[k].metrics);
  }
  Json j{{"trial", t.trial},
         {"retained", t.trial == 0 || t.decision.retained},
         {"record", record},
         {"force", force},
         {"measures", m.empty() ? "estimated" : "given"},
         {"metrics", MetricsJsonOf(t.metrics)},
         {"next_input_fnv", next_fnv}};
  if (!one) j["mesh_metrics"] = per_mesh;
  if (!m.empty()) j["given"] = given;
  if (t.trial > 0)
    j["decision"] = {{"safe", t.decision.safe}, {"failed", t.decision.failed}, {"gamma_used", t.decision.gamma_used},
                     {"gamma_next", t.decision.gamma_next}};
  return j;
}

std::vector<RigMeasures> RigMeasuresOf(const Json& line, const std::vector<std::string>& meshes) {
  if (!line.contains("given")) return {};
  const Json& g = line.at("given");
  auto of = [](const Json& o) {
    return RigMeasures{o.at("contact_loss_pct").get<double>(), o.at("reengagements").get<long>(),
                       o.at("mesh_force_peak_kN").get<double>()};
  };
  if (meshes.size() == 1 && meshes[0].empty()) return {of(g)};
  std::vector<RigMeasures> out;
  for (const auto& m : meshes) out.push_back(of(g.at(m)));
  return out;
}

namespace {

// the journal's whole lines and where they end: only a last line without its newline is a
// line cut by a crash (one write(2) of "json\n" stops short of the newline); any other line
// that does not parse is damage, refused with its line number and nothing changed
std::vector<Json> WholeLines(const std::string& path, std::size_t* whole_bytes) {
  std::vector<Json> out;
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  int line = 0;
  while (true) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // what is left is a cut line (or nothing)
    ++line;
    const std::string l = text.substr(pos, nl - pos);
    if (!Json::accept(l))
      throw std::runtime_error(path + ":" + std::to_string(line) +
                               ": not a journal line (the journal is damaged; nothing was changed: restore it from a "
                               "backup, or remove the lines from this one on to learn again from here)");
    out.push_back(Json::parse(l));
    pos = nl + 1;
  }
  if (whole_bytes) *whole_bytes = pos;
  return out;
}

}  // namespace

std::vector<Json> ReadRigJournal(const std::string& dir) { return WholeLines((fs::path(dir) / kJournal).string(), nullptr); }

void AppendRigJournal(const std::string& dir, const Json& line) {
  const std::string path = (fs::path(dir) / kJournal).string();
  // drop a cut last line first: the journal ends at its last whole line
  std::size_t whole = 0;
  (void)WholeLines(path, &whole);
  std::error_code ec;
  if (fs::exists(path, ec) && fs::file_size(path, ec) != whole) fs::resize_file(path, whole, ec);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  const std::string text = line.dump() + "\n";
  const ssize_t w = ::write(fd, text.data(), text.size());
  const int err = errno;
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (w != static_cast<ssize_t>(text.size()) || !synced)
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(w < 0 ? err : errno));
}

void WriteDurably(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    }
  }
  SyncPath(tmp);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path + ": " + ec.message());
  }
  SyncPath(fs::path(path).parent_path().string());
}

}  // namespace gearilc::io
