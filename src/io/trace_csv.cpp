#include <cstdio>
#include <memory>
#include <stdexcept>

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
}  // namespace

// one row per grid sample, SI units named in the header; %.17g round-trips doubles
void WriteTraceCsv(const std::string& path, const TrialResult& trial) {
  File f = Open(path);
  std::fputs("t_s,x_rel_m,v_rel_m_per_s,theta_avg_rad,omega_avg_rad_per_s,x_gap_m,e_m,k_t_N_per_m,"
             "F_n_N,F_mesh_N,F_load_N,F_c_N,a_ctrl_rad_per_s2,I_c,s_c,F_cmd_N,T_pinion_N_m,T_gear_N_m\n", f.get());
  const Trace& t = trial.trace;
  // a trace built without the driver may lack the commanded force and the torques
  const bool full = t.F_cmd_N.size() == t.size() && t.T_pinion_N_m.size() == t.size() && t.T_gear_N_m.size() == t.size();
  // a drivetrain: then every mesh's, body's and shaft's columns, prefixed by its name
  if (!t.meshes.empty()) {
    std::fseek(f.get(), -1, SEEK_CUR);  // the header's newline
    for (const auto& m : t.meshes)
      for (const char* c : {"x_rel_m", "v_rel_m_per_s", "x_gap_m", "e_m", "k_t_N_per_m", "F_n_N", "F_mesh_N", "I_c", "s_c"})
        std::fprintf(f.get(), ",%s.%s", m.name.c_str(), c);
    for (const auto& b : t.bodies) {
      std::fprintf(f.get(), ",%s.theta_rad,%s.omega_rad_per_s", b.name.c_str(), b.name.c_str());
      if (!b.x_m.empty()) std::fprintf(f.get(), ",%s.x_m,%s.y_m", b.name.c_str(), b.name.c_str());
    }
    for (const auto& s : t.shafts) std::fprintf(f.get(), ",%s.torque_N_m", s.name.c_str());
    std::fputc('\n', f.get());
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::fprintf(f.get(),
                 "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d,%.17g,%.17g,%.17g",
                 t.t_s[i], t.x_rel_m[i], t.v_rel_m_per_s[i], t.theta_avg_rad[i], t.omega_avg_rad_per_s[i],
                 t.x_gap_m[i], t.e_m[i], t.k_t_N_per_m[i], t.F_n_N[i], t.F_mesh_N[i], t.F_load_N[i],
                 t.F_c_N[i], t.a_ctrl_rad_per_s2[i], t.I_c[i], t.s_c[i], full ? t.F_cmd_N[i] : t.F_c_N[i],
                 full ? t.T_pinion_N_m[i] : 0.0, full ? t.T_gear_N_m[i] : 0.0);
    for (const auto& m : t.meshes)
      std::fprintf(f.get(), ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d", m.x_rel_m[i], m.v_rel_m_per_s[i],
                   m.x_gap_m[i], m.e_m[i], m.k_t_N_per_m[i], m.F_n_N[i], m.F_mesh_N[i], m.I_c[i], m.s_c[i]);
    for (const auto& b : t.bodies) {
      std::fprintf(f.get(), ",%.17g,%.17g", b.theta_rad[i], b.omega_rad_per_s[i]);
      if (!b.x_m.empty()) std::fprintf(f.get(), ",%.17g,%.17g", b.x_m[i], b.y_m[i]);
    }
    for (const auto& s : t.shafts) std::fprintf(f.get(), ",%.17g", s.torque_N_m[i]);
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

std::string InputsCsv(const std::vector<std::vector<double>>& u_exec_kN, double fs) {
  std::string csv = "t_s";
  for (std::size_t j = 0; j < u_exec_kN.size(); ++j) csv += ",u_exec_" + std::to_string(j) + "_kN";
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
