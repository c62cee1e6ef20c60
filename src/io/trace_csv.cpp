#include <cstdio>
#include <memory>
#include <stdexcept>

#include "gearilc/integrate/signals.hpp"
#include "gearilc/io/trace_csv.hpp"

namespace gearilc::io {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { if (f) std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File Open(const std::string& path) {
  File f(std::fopen(path.c_str(), "w"));
  if (!f) throw std::runtime_error("cannot write " + path);
  return f;
}
// one column's samples: a member read in place, or values made for it (a stand-in, a scale)
struct Column {
  const double* real = nullptr;
  const int* flag = nullptr;
  std::vector<double> made;
};

template <class Owner>
void AddColumns(const Owner& o, const std::vector<Signal<Owner>>& table, std::size_t n, std::vector<Column>* cols) {
  for (const auto& s : table) {
    if (!s.Present(o)) continue;
    Column c;
    if (s.flag && (o.*s.flag).size() == n) c.flag = (o.*s.flag).data();
    else if (s.Plain(o, n)) c.real = (o.*s.real).data();
    else c.made = s.Values(o, n), c.real = c.made.data();
    cols->push_back(std::move(c));
  }
}
}  // namespace

// one row per grid sample, SI units named in the header (integrate/signals.hpp: the flat
// signals, then every mesh's, body's and shaft's prefixed by its name); %.17g round-trips doubles
void WriteTraceCsv(const std::string& path, const TrialResult& trial) {
  File f = Open(path);
  const Trace& t = trial.trace;
  const std::size_t n = t.size();
  const std::vector<std::string> names = TraceColumns(t);
  std::vector<Column> cols;
  AddColumns(t, TraceSignals(), n, &cols);
  for (const auto& m : t.meshes) AddColumns(m, MeshSignals(), n, &cols);
  for (const auto& b : t.bodies) AddColumns(b, BodySignals(), n, &cols);
  for (const auto& s : t.shafts) AddColumns(s, ShaftSignals(), n, &cols);
  if (cols.size() != names.size()) throw std::logic_error("trace CSV: the columns and their names disagree");
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (j) std::fputc(',', f.get());
    std::fputs(names[j].c_str(), f.get());
  }
  std::fputc('\n', f.get());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (j) std::fputc(',', f.get());
      if (cols[j].flag) std::fprintf(f.get(), "%d", cols[j].flag[i]);
      else std::fprintf(f.get(), "%.17g", cols[j].real[i]);
    }
    std::fputc('\n', f.get());
  }
  if (std::ferror(f.get())) throw std::runtime_error("error writing " + path);
}

void WriteEventsCsv(const std::string& path, const TrialResult& trial) {
  File f = Open(path);
  const auto& meshes = trial.trace.meshes;
  std::fputs(meshes.empty() ? "time_s,kind,flank,approach_velocity_m_per_s,impact_energy_J\n"
                            : "time_s,kind,flank,approach_velocity_m_per_s,impact_energy_J,mesh\n",
             f.get());
  for (const auto& e : trial.events) {
    std::fprintf(f.get(), "%.17g,%s,%d,%.17g,%.17g", e.t_s, EventKindName(e.kind), e.flank,
                 e.approach_velocity_m_per_s, e.impact_energy_J);
    if (!meshes.empty()) std::fprintf(f.get(), ",%s", meshes.at(static_cast<std::size_t>(e.mesh)).name.c_str());
    std::fputc('\n', f.get());
  }
  if (std::ferror(f.get())) throw std::runtime_error("error writing " + path);
}

std::string InputsCsv(const std::vector<std::vector<double>>& u_exec_kN, double fs, const std::string& unit) {
  std::string csv = "t_s";
  for (std::size_t j = 0; j < u_exec_kN.size(); ++j) csv += ",u_exec_" + std::to_string(j) + "_" + unit;
  csv += "\n";
  char buf[40];
  const std::size_t n = u_exec_kN.empty() ? 0 : u_exec_kN[0].size();
  for (std::size_t k = 0; k < n; ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(k) / fs);
    csv += buf;
    for (const auto& row : u_exec_kN) {
      std::snprintf(buf, sizeof buf, ",%.17g", row[k]);
      csv += buf;
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace gearilc::io
