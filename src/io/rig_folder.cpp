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

// the header's column names (the first line that is not blank or a comment)
std::vector<std::string> Header(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the measured record: " + std::strerror(errno));
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) {
      while (!c.empty() && c.front() == ' ') c.erase(c.begin());
      while (!c.empty() && c.back() == ' ') c.pop_back();
      cols.push_back(c);
    }
    return cols;
  }
  throw ConfigError(path + ":1:1: the measured record is empty (expected the header t_s,dte_um)");
}

}  // namespace

std::string RigInputCsv(const std::vector<double>& u, double fs) {
  std::string csv = "t_s,u_kN\n";
  for (std::size_t k = 0; k < u.size(); ++k) csv += Num(static_cast<double>(k) / fs) + "," + Num(u[k]) + "\n";
  return csv;
}

std::string RigRecordCsv(const RigRecord& r, double fs) {
  const bool force = !r.force_kN.empty();
  std::string csv = force ? "t_s,dte_um,mesh_force_kN\n" : "t_s,dte_um\n";
  for (std::size_t k = 0; k < r.dte_um.size(); ++k) {
    csv += Num(static_cast<double>(k) / fs) + "," + Num(r.dte_um[k]);
    if (force) csv += "," + Num(r.force_kN[k]);
    csv += "\n";
  }
  return csv;
}

RigRecord ReadRigRecord(const std::string& path, std::size_t n, double fs, std::string* warning) {
  const auto header = Header(path);
  bool has_force = false;
  for (const auto& c : header) has_force = has_force || c == "mesh_force_kN";
  std::vector<std::string> cols = {"t_s", "dte_um"};
  if (has_force) cols.push_back("mesh_force_kN");
  const config::CsvTable t = config::ReadCsv(path, cols, "--measured");
  auto at = [&](std::size_t row, std::size_t col) {
    return path + ":" + std::to_string(t.lines[row]) + ":" + std::to_string(t.at[row][col]) + ": --measured: ";
  };
  if (t.rows.size() < 2) throw ConfigError(path + ": --measured: " + std::to_string(t.rows.size()) + " rows; a record needs the grid's " + std::to_string(n));
  for (std::size_t i = 1; i < t.rows.size(); ++i)
    if (!(t.rows[i][0] > t.rows[i - 1][0])) throw ConfigError(at(i, 0) + "t_s must increase (" + Num(t.rows[i][0]) + " after " + Num(t.rows[i - 1][0]) + ")");
  const double horizon = static_cast<double>(n - 1) / fs, half = 0.5 / fs;
  // on the grid: as many rows, each at k / fs within a thousandth of a sample
  bool on_grid = t.rows.size() == n;
  for (std::size_t k = 0; on_grid && k < n; ++k) on_grid = std::fabs(t.rows[k][0] - static_cast<double>(k) / fs) <= 1e-3 / fs;
  RigRecord r;
  if (on_grid) {
    for (const auto& row : t.rows) {
      r.dte_um.push_back(row[1]);
      if (has_force) r.force_kN.push_back(row[2]);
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
    r.dte_um.push_back(a[1] + w * (b[1] - a[1]));
    if (has_force) r.force_kN.push_back(a[2] + w * (b[2] - a[2]));
  }
  if (warning) {
    const double rate = static_cast<double>(t.rows.size() - 1) / (t.rows.back()[0] - t.rows.front()[0]);
    *warning = path + ": " + std::to_string(t.rows.size()) + " rows at about " + Num(std::round(rate)) +
               " Hz resampled onto the learning grid (" + std::to_string(n) + " samples at " + Num(fs) +
               " Hz) by linear interpolation";
  }
  return r;
}

RigMeasures ReadRigMeasures(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the measures: " + std::strerror(errno));
  Json j;
  try {
    j = Json::parse(in);
  } catch (const std::exception& e) {
    throw ConfigError(path + ": --measures: not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw ConfigError(path + ": --measures: expected an object {contact_loss_pct, reengagements, mesh_force_peak_kN}");
  for (const auto& [k, v] : j.items())
    if (k != "contact_loss_pct" && k != "reengagements" && k != "mesh_force_peak_kN")
      throw ConfigError(path + ": --measures: " + k + ": not a measure (contact_loss_pct, reengagements, mesh_force_peak_kN)");
  auto number = [&](const char* k) {
    if (!j.contains(k) || !j.at(k).is_number()) throw ConfigError(path + ": --measures: " + k + ": missing, or not a number");
    const double v = j.at(k).get<double>();
    if (!std::isfinite(v) || v < 0) throw ConfigError(path + ": --measures: " + k + ": must be a finite number >= 0");
    return v;
  };
  RigMeasures m;
  m.contact_loss_pct = number("contact_loss_pct");
  if (m.contact_loss_pct > 100) throw ConfigError(path + ": --measures: contact_loss_pct: a percentage, at most 100");
  const double re = number("reengagements");
  if (re != std::floor(re) || re > 1e15) throw ConfigError(path + ": --measures: reengagements: a whole count");
  m.reengagements = static_cast<long>(re);
  m.mesh_force_peak_kN = number("mesh_force_peak_kN");
  return m;
}

Json RigTrialJson(const RigTrial& t, const std::optional<RigMeasures>& m, const std::string& record,
                  const std::string& next_fnv) {
  const auto& x = t.metrics;
  Json j{{"trial", t.trial},
         {"retained", t.trial == 0 || t.decision.retained},
         {"record", record},
         {"force", t.force_measured ? "measured" : "estimated"},
         {"measures", m ? "given" : "estimated"},
         {"metrics",
          {{"dte_ac_rms_um", x.dte_ac_rms_um}, {"mesh_force_ac_rms_kN", x.mesh_force_ac_rms_kN},
           {"dte_p2p_um", x.dte_p2p_um}, {"mesh_force_p2p_kN", x.mesh_force_p2p_kN},
           {"mesh_force_peak_kN", x.mesh_force_peak_kN}, {"contact_loss_pct", x.contact_loss_pct},
           {"reengagements", x.reengagements}}},
         {"next_input_fnv", next_fnv}};
  if (m) j["given"] = {{"contact_loss_pct", m->contact_loss_pct}, {"reengagements", m->reengagements},
                       {"mesh_force_peak_kN", m->mesh_force_peak_kN}};
  if (t.trial > 0)
    j["decision"] = {{"safe", t.decision.safe}, {"failed", t.decision.failed}, {"gamma_used", t.decision.gamma_used},
                     {"gamma_next", t.decision.gamma_next}};
  return j;
}

std::optional<RigMeasures> RigMeasuresOf(const Json& line) {
  if (!line.contains("given")) return std::nullopt;
  const Json& g = line.at("given");
  return RigMeasures{g.at("contact_loss_pct").get<double>(), g.at("reengagements").get<long>(),
                     g.at("mesh_force_peak_kN").get<double>()};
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
