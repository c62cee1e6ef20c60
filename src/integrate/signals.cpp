#include "gearilc/integrate/signals.hpp"

namespace gearilc {

// the flat trace, in the CSV's column order (the derived views dte_um and mesh_force_kN last)
const std::vector<Signal<Trace>>& TraceSignals() {
  using T = Trace;
  static const std::vector<Signal<T>> s = {
      {"t", "s", "s", "time", &T::t_s},
      {"x_rel", "m", "m", "relative displacement along the line of action (the DTE coordinate)", &T::x_rel_m},
      {"v_rel", "m_per_s", "m s-1", "relative velocity along the line of action", &T::v_rel_m_per_s},
      {"theta_avg", "rad", "rad", "mean angle of the pinion", &T::theta_avg_rad},
      {"omega_avg", "rad_per_s", "rad s-1", "mean angular speed of the pinion", &T::omega_avg_rad_per_s},
      {"x_gap", "m", "m", "clearance coordinate x_rel - e (Eq. 9)", &T::x_gap_m},
      {"e", "m", "m", "static transmission error e(theta_avg), every term (Eq. 8)", &T::e_m},
      {"k_t", "N_per_m", "N m-1", "bounded mesh stiffness k_t (Eq. 6-7)", &T::k_t_N_per_m},
      {"F_n", "N", "N", "normal contact force (Eq. 14)", &T::F_n_N},
      {"F_mesh", "N", "N", "signed mesh force s_c F_n (Eq. 14)", &T::F_mesh_N},
      {"F_load", "N", "N", "equivalent load F_static + C_v omega + C_a omega |omega| + F_dist (Eq. 3)", &T::F_load_N},
      {"F_c", "N", "N", "applied line-of-action force (Eq. 18), held over each sample", &T::F_c_N},
      {"a_ctrl", "rad_per_s2", "rad s-2", "speed-channel controller acceleration (compare's PIDs; 0 otherwise)",
       &T::a_ctrl_rad_per_s2},
      {"I_c", "", "1", "contact flag: 1 when |x_gap| > b_half (Eq. 11)", nullptr, &T::I_c},
      {"s_c", "", "1", "active flank sign(f_b): +1, -1, 0 inside the dead zone (Eq. 11)", nullptr, &T::s_c},
      {"F_cmd", "N", "N", "commanded line-of-action force 1000 (u + u_fb); F_c unless an actuator stands between",
       &T::F_cmd_N, nullptr, 1.0, false, &T::F_c_N},
      {"T_pinion", "N_m", "N m", "pinion shaft torque equivalent to the applied force, r_p F_c", &T::T_pinion_N_m},
      {"T_gear", "N_m", "N m", "gear shaft torque equivalent to the applied force, r_g F_c", &T::T_gear_N_m},
      // a derived view, named with its unit in every writer (the HDF5 name of gearsim 1.x)
      {"dte_um", "", "um", "dynamic transmission error: x_rel in micrometres", &T::x_rel_m, nullptr, 1e6},
      {"mesh_force_kN", "", "kN", "signed mesh force in kilonewtons", &T::F_mesh_N, nullptr, 1e-3},
  };
  return s;
}

const std::vector<Signal<MeshTrace>>& MeshSignals() {
  using M = MeshTrace;
  static const std::vector<Signal<M>> s = {
      {"x_rel", "m", "m", "deflection along the mesh's line of action (its DTE coordinate)", &M::x_rel_m},
      {"v_rel", "m_per_s", "m s-1", "deflection rate", &M::v_rel_m_per_s},
      {"theta_avg", "rad", "rad", "rigid-motion angle of the mesh's pinion", &M::theta_avg_rad},
      {"omega_avg", "rad_per_s", "rad s-1", "rigid-motion speed of the mesh's pinion", &M::omega_avg_rad_per_s},
      {"x_gap", "m", "m", "clearance coordinate x_rel - e (Eq. 9)", &M::x_gap_m},
      {"e", "m", "m", "static transmission error (Eq. 8)", &M::e_m},
      {"k_t", "N_per_m", "N m-1", "bounded mesh stiffness k_t (Eq. 6-7)", &M::k_t_N_per_m},
      {"F_n", "N", "N", "normal contact force (Eq. 14)", &M::F_n_N},
      {"F_mesh", "N", "N", "signed mesh force s_c F_n (Eq. 14)", &M::F_mesh_N},
      {"I_c", "", "1", "contact flag (Eq. 11)", nullptr, &M::I_c},
      {"s_c", "", "1", "active flank: +1, -1, 0 inside the dead zone", nullptr, &M::s_c},
      {"dte_um", "", "um", "dynamic transmission error: x_rel in micrometres", &M::x_rel_m, nullptr, 1e6},
      {"mesh_force_kN", "", "kN", "signed mesh force in kilonewtons", &M::F_mesh_N, nullptr, 1e-3},
  };
  return s;
}

const std::vector<Signal<BodyTrace>>& BodySignals() {
  using B = BodyTrace;
  static const std::vector<Signal<B>> s = {
      {"theta", "rad", "rad", "angle, in the sense the drive turns the body", &B::theta_rad},
      {"omega", "rad_per_s", "rad s-1", "angular speed", &B::omega_rad_per_s},
      {"x", "m", "m", "centre's translation in x on its bearing", &B::x_m, nullptr, 1.0, true},
      {"y", "m", "m", "centre's translation in y on its bearing", &B::y_m, nullptr, 1.0, true},
  };
  return s;
}

const std::vector<Signal<ShaftTrace>>& ShaftSignals() {
  using S = ShaftTrace;
  static const std::vector<Signal<S>> s = {
      {"torque", "N_m", "N m", "twist torque k phi + c phi_dot (phi: the from body's angle less the to body's)",
       &S::torque_N_m},
  };
  return s;
}

namespace {
template <class Owner>
void Prefixed(const std::vector<Owner>& owners, const std::vector<Signal<Owner>>& table,
              std::vector<std::string>* out) {
  for (const Owner& o : owners)
    for (const auto& s : table)
      if (s.Present(o)) out->push_back(o.name + "." + s.Column());
}
}  // namespace

namespace {
template <class Owner>
const Signal<Owner>* Find(const std::vector<Signal<Owner>>& table, const std::string& column) {
  for (const auto& s : table)
    if (s.Column() == column) return &s;
  return nullptr;
}
}  // namespace

std::optional<std::vector<double>> ColumnValues(const Trace& trace, const std::string& column) {
  // "<mesh>.<signal>" (a set's mesh names have dots: ps1.sun_planet1)
  if (const auto dot = column.rfind('.'); dot != std::string::npos) {
    const Signal<MeshTrace>* s = Find(MeshSignals(), column.substr(dot + 1));
    if (!s) return std::nullopt;
    for (const auto& m : trace.meshes)
      if (m.name == column.substr(0, dot)) return s->Values(m, trace.size());
    return std::nullopt;
  }
  const Signal<Trace>* s = Find(TraceSignals(), column);
  if (!s) return std::nullopt;
  return s->Values(trace, trace.size());
}

std::vector<std::string> TargetColumns() {
  std::vector<std::string> c;
  for (const auto& s : TraceSignals())
    if (s.real && s.real != &Trace::t_s) c.push_back(s.Column());
  return c;
}

bool IsTargetColumn(const std::string& column) {
  if (const auto dot = column.rfind('.'); dot != std::string::npos) {
    const Signal<MeshTrace>* s = Find(MeshSignals(), column.substr(dot + 1));
    return dot > 0 && s && s->real;
  }
  const Signal<Trace>* s = Find(TraceSignals(), column);
  return s && s->real && s->real != &Trace::t_s;
}

std::vector<std::string> TraceColumns(const Trace& trace) {
  std::vector<std::string> c;
  for (const auto& s : TraceSignals()) c.push_back(s.Column());
  Prefixed(trace.meshes, MeshSignals(), &c);
  Prefixed(trace.bodies, BodySignals(), &c);
  Prefixed(trace.shafts, ShaftSignals(), &c);
  return c;
}

}  // namespace gearilc
