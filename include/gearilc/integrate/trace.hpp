#pragma once
// The record of one trial: signals on the uniform sampling grid, the located switching
// events, and the solver's statistics. Signals are stored in SI units.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "gearilc/model/hybrid_system.hpp"

namespace gearilc {

// one located switching event
struct Event {
  double t_s = 0.0;
  EventKind kind = EventKind::kContactLoss;
  int flank = 0;  // flank after the event (+1, -1, 0 in the dead zone)
  // an impact (re-engagement, flank switch): the approach velocity, the rate of delta at the
  // root (Eq. 12) on the flank struck, and the impact energy m_eq delta_dot^2 / 2; 0 otherwise
  double approach_velocity_m_per_s = 0.0;
  double impact_energy_J = 0.0;
  int mesh = 0;  // the mesh whose surface fired (the model's mesh order; 0 for a stage switch)
};

// what the integrator did, for the summary and the benchmarks
struct SolverStats {
  long steps = 0;          // accepted steps
  long rhs_evals = 0;      // right-hand-side evaluations
  long witness_evals = 0;  // root-function (witness) evaluations
  long root_returns = 0;   // located events
  long reinits = 0;        // integrator restarts (events, stage switches, input changes)
  long error_test_fails = 0;  // steps rejected by the local error test (CVODE)
  long nonlinear_fails = 0;   // steps rejected because the corrector did not converge (CVODE)
  double wall_s = 0.0;     // wall time of the trial
};

// one mesh's signals in a drivetrain, in SI units (x_rel: its line-of-action deflection)
struct MeshTrace {
  std::string name;
  std::vector<double> x_rel_m, v_rel_m_per_s, x_gap_m, e_m, k_t_N_per_m, F_n_N, F_mesh_N;
  std::vector<double> theta_avg_rad, omega_avg_rad_per_s;  // the rigid angle and speed of its pinion
  std::vector<int> I_c, s_c;
  void Reserve(std::size_t n);
};
// one body's motion: its angle and speed (rigid motion plus elastic), and its centre's
// translation on a bearing (empty without one)
struct BodyTrace {
  std::string name;
  std::vector<double> theta_rad, omega_rad_per_s, x_m, y_m;
};
// one shaft's twist torque k phi + c phi_dot
struct ShaftTrace {
  std::string name;
  std::vector<double> torque_N_m;
};

// the sampled signals, one entry per grid sample k = 0 .. N; in a drivetrain the flat
// columns are the controlled mesh's (x_rel its deflection, theta_avg and omega_avg the
// task's rigid angle and speed at its pinion) and meshes, bodies and shafts hold the rest
struct Trace {
  std::vector<double> t_s, x_rel_m, v_rel_m_per_s, theta_avg_rad, omega_avg_rad_per_s;
  std::vector<double> x_gap_m, e_m, k_t_N_per_m, F_n_N, F_mesh_N, F_load_N, F_c_N;
  std::vector<double> a_ctrl_rad_per_s2;  // speed-channel controller acceleration (0 without one)
  std::vector<double> F_cmd_N;            // commanded force (F_c_N is the applied one; equal without an actuator)
  std::vector<double> T_pinion_N_m, T_gear_N_m;  // equivalent shaft torques of the applied force, r F
  std::vector<int> I_c, s_c;
  std::vector<MeshTrace> meshes;    // every mesh, in config order (empty for the paper's pair)
  std::vector<BodyTrace> bodies;    // every body
  std::vector<ShaftTrace> shafts;   // every shaft

  std::size_t size() const { return t_s.size(); }
  void Reserve(std::size_t n);
  // one sample of the flat columns: the (controlled) mesh's x_rel and v_rel, the rigid angle and speed
  void Append(double t, double x_rel_m, double v_rel_m_per_s, double theta_rad, double omega_rad_per_s,
              const Observation& o);
};

struct TrialResult {
  Trace trace;
  std::vector<Event> events;
  SolverStats stats;
  StateVector final_state;  // the model's state at the horizon
  std::array<long, kNumEventKinds> EventCounts() const;
};

}  // namespace gearilc
