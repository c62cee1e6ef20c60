#pragma once
// A drivetrain: N bodies that rotate (and, on a bearing, translate in the plane), shafts
// (torsional spring-dampers) between them, meshes (each the full mesh model of mesh_model.hpp)
// acting along their lines of action, a drive and loads, as one HybridSystem.
//
// Coordinates (docs/model.md, "Drivetrains"). q holds every body's angle, each in the sense
// the drive turns it, and the translations of the bodies on bearings. Every connection
// deflects linearly in q: a mesh delta = r_p theta_p - r_g theta_g + n.(u_p - u_g), a shaft
// phi = theta_from - theta_to, a bearing x or y. The rigid mode r (no connection deflects;
// r = 1 at the drive body) carries the task: q = r s(t) + B eta, with s the task angle
// (s'' = a_cmd, the paper's theta_avg) and eta the deflections of n - 1 independent
// connections (meshes first, then shafts, then bearings), E B = I. The drive's torque acts
// where the drive holds the motion, so it drops out of B' (M q'' - F) = 0:
//   mean drive: B = M^-1 E^T (E M^-1 E^T)^-1, r' M B = 0: the train's mass-weighted mean
//     motion follows the task, as the paper's hybrid coordinates do; eta'' = E M^-1 F;
//   body drive: B has no entry at the drive body, whose angle is the task's (an ideal
//     speed source); eta'' = (B' M B)^-1 (B' F - B' M r a_cmd).
// Two bodies and one mesh with the mean drive give the paper's x_rel, m_eq and Eq. 4.

#include <complex>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gearilc/model/hybrid_system.hpp"
#include "gearilc/model/mesh_model.hpp"
#include "gearilc/model/planetary_set.hpp"

namespace gearilc {

struct DrivetrainBody {
  std::string name;
  double inertia_kg_m2 = 0.0;
  double mass_kg = 0.0;  // > 0 with a bearing: the centre translates in x and y
  std::string set;       // the planetary set that added it (planetary_set.hpp); empty: the user's
};
struct DrivetrainShaft {
  std::string name, from, to;  // body names; to "ground": a torsional support (a held ring)
  double stiffness_N_m_per_rad = 0.0;
  double damping_N_m_s_per_rad = 0.0;
};
struct DrivetrainBearing {
  std::string body;
  double stiffness_N_per_m = 0.0;  // isotropic in x and y
  double damping_N_s_per_m = 0.0;
  // on a carrier (a planet's bearing): the carrier body, the planet's angle psi on it and the
  // radius r_c of its pin; the bearing then deflects radially e_r . (u_c - u_p) and
  // tangentially e_t . (u_c - u_p) + r_c theta_c (Lin and Parker 1999); empty: on the ground
  std::string on;
  double position_rad = 0.0;
  double radius_m = 0.0;
  double position_error_m = 0.0;  // on a carrier: the pin's tangential position error (ahead: +)
  std::string set;                 // the planetary set that added it; empty: the user's
};
struct DrivetrainMesh {
  std::string name, pinion, gear;  // body names
  // the direction of the line of action in the plane (on which the pinion's contact point
  // moves as it turns forward): the bodies' translations project onto it
  double line_of_action_rad = 1.5707963267948966;  // 90 deg: along y (Kahraman 1994)
  GearParams params;  // geometry, stiffness, TE, backlash, contact law and damping (inertias unused)
  // this mesh's model terms, in with the config's terms (every mesh's): ablate's per-mesh cases
  ModelTerms terms;
  // its phase against its set's first mesh, in mesh cycles (Parker and Lin 2004's gamma): the
  // TVMS and TE phases run Z_p theta - 2 pi gamma; 0 for a fixed-axis mesh
  double phase_cycles = 0.0;
  std::string set;  // the planetary set that added it; empty: the user's
};
// a load: a torque at a body that resists its forward turning, T = T0 + C_v w + C_a w |w|,
// or a force along a mesh's line of action with the paper's sign and speed terms (Eq. 3),
// applied as the torque pair F r_p (pinion) and -F r_g (gear); w is the rigid-motion speed
// of the body (of the pinion for a mesh load)
struct DrivetrainLoad {
  std::string body;  // a torque load ...
  std::string mesh;  // ... or a line-of-action load
  double torque_N_m = 0.0;
  double speed_linear_N_m_s_per_rad = 0.0;
  double speed_quadratic_N_m_s2_per_rad2 = 0.0;
  double force_N = 0.0;
  double speed_linear_N_s_per_rad = 0.0;
  double speed_quadratic_N_s2_per_rad2 = 0.0;
};

// an actuator: a force along a mesh's line of action, applied as the paper's F_c is (the
// torque pair F r_p at the pinion and -F r_g at the gear), or a torque on a body in its
// forward sense (a motor's torque command on the motor, an auxiliary actuator on a shaft's
// body). Its input is held on each sample, in N or N m
struct DrivetrainActuator {
  std::string name;
  enum class Kind { kLineOfAction, kTorque } kind = Kind::kLineOfAction;
  std::string mesh;  // a line-of-action actuator's mesh
  std::string body;  // a torque actuator's body
};

struct DrivetrainParams {
  std::vector<DrivetrainBody> bodies;
  std::vector<DrivetrainShaft> shafts;
  std::vector<DrivetrainBearing> bearings;
  std::vector<DrivetrainMesh> meshes;
  std::vector<DrivetrainLoad> loads;
  std::string drive_body;       // the task is this body's rigid-motion speed
  // mean: the train's mass-weighted mean motion follows the task (the paper's hybrid
  // reference); body: the drive body's angle is the task's (an ideal speed-controlled motor)
  enum class Drive { kMean, kBody } drive = Drive::kMean;
  std::string controlled_mesh;  // the learner's mesh (learning.mesh); empty: the first
  // the actuators, in input order; empty: one line-of-action actuator on the controlled mesh
  std::vector<DrivetrainActuator> actuators;
  // planetary sets as written (drivetrain.planetary_sets); ExpandPlanetarySets appends their
  // planets, bearings and meshes to the lists above
  std::vector<PlanetarySet> planetary_sets;

  bool empty() const { return bodies.empty(); }
  // a planetary structure: a bearing on a carrier or a torsional support to the ground; its
  // rigid mode is the null space of every connection's row (RigidRatios walks fixed axes only)
  bool Planetary() const;
  // names resolve, the connections make one kinematic chain; the key path and a sentence
  std::optional<Invalid> Check() const;
  int BodyIndex(const std::string& name) const;  // -1 when absent
  // each body's carrier (the body its bearing sits on: a planet's), -1 for none
  std::vector<int> CarrierOf() const;
  int MeshIndex(const std::string& name) const;
  int ActuatorIndex(const std::string& name) const;
};

// the key path of mesh i's key given by the path of the section key it is read by:
// "gear.module_mm" is "drivetrain.meshes[1].geometry.module_mm" (a mesh's gear keys are its
// geometry), "stiffness.mean_N_per_m" is "drivetrain.meshes[1].stiffness.mean_N_per_m"
std::string MeshKeyPath(std::size_t mesh, std::string_view section_path);

// each body's rigid-motion speed per unit drive speed, by the tooth ratios from the drive body
// along shafts and meshes; seen (optional): which bodies the drive reaches
std::vector<double> RigidRatios(const DrivetrainParams& params, std::vector<char>* seen = nullptr);

// the linear part of a drivetrain, with every mesh at its mean stiffness in contact: what
// `gearsim modes` solves and what the tests check against their own eigen-solutions
struct LinearDrivetrain {
  std::vector<std::string> dof_names;  // "motor.theta", "p1.x", ...
  std::vector<double> mass;            // diagonal of M (kg m^2 or kg)
  std::vector<std::vector<double>> K, C;  // n x n in q, every mesh at k_m and c_m
  std::vector<double> rigid_mode;      // r (1 at the drive body)
  // per connection: its name, kind ("mesh", "shaft", "bearing"), stiffness, damping and row
  struct Element {
    std::string name, kind;
    double k = 0.0, c = 0.0;
    std::vector<double> row;
  };
  std::vector<Element> elements;
};

class Drivetrain final : public HybridSystem {
 public:
  // params: checked (DrivetrainParams::Check); each mesh's params with its switched-off
  // terms applied (ApplyTerms)
  Drivetrain(const DrivetrainParams& params, const Task& task);

  const DrivetrainParams& params() const { return p_; }
  const MeshModel& mesh(int m) const { return meshes_[static_cast<std::size_t>(m)].model; }
  int controlled() const { return controlled_; }
  // the rigid-motion ratio of a body (its speed per unit task speed)
  double Ratio(int body) const { return rigid_[static_cast<std::size_t>(theta_dof_[static_cast<std::size_t>(body)])]; }
  const LinearDrivetrain& linear() const { return linear_; }
  // the mesh's rolling angle per unit task angle: its pinion's rigid-motion ratio, relative to
  // the planet's carrier when the mesh has a planet (the angle its TVMS and TE run on)
  double MeshPhaseRatio(int m) const { return meshes_[static_cast<std::size_t>(m)].phase_ratio; }
  // the rolling angle's offset at task angle 0 (a planet's mesh phasing; 0 otherwise)
  double MeshPhaseOffset(int m) const { return meshes_[static_cast<std::size_t>(m)].phase_offset_rad; }
  // the mesh's equivalent mass on its line of action, 1 / (D M^-1 D')
  double EquivalentMass(int m) const { return meshes_[static_cast<std::size_t>(m)].m_eq_kg; }

  std::size_t size() const override { return 2 * (n_eta_ + 1); }
  std::size_t mesh_count() const override { return meshes_.size(); }
  std::vector<CoordinateKind> Kinds() const override { return kinds_; }
  std::string MeshName(int m) const override { return p_.meshes[static_cast<std::size_t>(m)].name; }
  const Task& task() const override { return task_; }
  const std::vector<TaskSegment>& task_segments() const override { return segments_; }
  const LoadDisturbance& disturbance() const override { return no_disturbance_; }
  StateVector InitialState() const override;
  Modes ClassifyModes(std::span<const double> x) const override;
  void Rhs(double t, std::span<const double> x, const Modes& modes, const Piece& piece, const HeldInput& held,
           std::span<double> dxdt) const override;
  void EvalWitnesses(std::span<const double> x, const Modes& modes, std::span<double> g) const override;
  void Directions(const Modes& modes, std::span<Direction> dir) const override;
  Mode Transition(int m, const Mode& mode, const Crossings& crossed) const override {
    return mesh(m).Transition(mode, crossed);
  }
  Impact ImpactAt(std::span<const double> x, int m, Flank flank) const override;
  SplitReference Reference() const override;
  MeshState Controlled(std::span<const double> x) const override { return Kin(x, controlled_); }
  double x_bias_m() const override { return x_bias_m_; }
  // mesh m's deflection at rest, its TE taken out: the zero of its DTE feedback (Eq. 16-17)
  double MeshBias(int m) const { return mesh_bias_m_[static_cast<std::size_t>(m)]; }
  std::size_t input_count() const override { return actuators_.size(); }
  // the line-of-action actuators' inputs on the controlled mesh, summed (0 if it has none: a
  // body's torque is no line-of-action force, and another mesh's force is not this one's)
  double ControlledForce(const HeldInput& held) const override;
  // the frequency response of every mesh's deflection to actuator a's input at omega, in m
  // per N (line of action) or m per N m (torque): the linear drivetrain (every mesh in contact
  // at k_m and c_m, the drive holding the task) under a harmonic input,
  // (K - omega^2 + i omega C) eta = A b; omega = 0: the static gain
  std::vector<std::complex<double>> FrequencyGain(int actuator, double omega_rad_per_s) const;
  double G_yu_kN_per_um() const override;
  std::pair<double, double> ControlledRadii() const override;
  void Record(double t, std::span<const double> x, const Modes& modes, double F_c_N, Trace* trace) const override;
  void ReserveRecord(std::size_t n, Trace* trace) const override;
  std::string Describe(std::span<const double> x, const Modes& modes) const override;

  // the body angles and speeds, and translations, at a state (q and q')
  void Generalised(std::span<const double> x, std::vector<double>* q, std::vector<double>* qdot) const;

 private:
  // a connection's deflection in eta: the weights of its row (W = D B), sparse
  struct Weights {
    std::vector<std::pair<std::size_t, double>> w;
    double Of(std::span<const double> x, std::size_t offset) const {  // offset 0: eta, 1: eta'
      double s = 0.0;
      for (const auto& [i, c] : w) s += c * x[2 * i + offset];
      return s;
    }
  };
  struct MeshSlot {
    MeshModel model;
    int pinion, gear;
    double r_p, r_g, m_eq_kg;
    Weights delta;                      // delta = W eta
    std::vector<double> a_force;        // eta'' per unit mesh force: -A D'
    std::vector<double> a_pair;         // eta'' per unit line-of-action load (torque pair)
    double phase_ratio = 0.0;           // the rolling angle per unit task angle (MeshPhaseRatio)
    double phase_offset_rad = 0.0;      // the rolling angle's offset, -2 pi gamma / Z_p
    // the mass an impact on this mesh meets: m_eq, or under a body drive 1 / (delta'' per unit
    // mesh force) with the drive's body held (an ideal speed source does not give way)
    double impact_mass_kg = 0.0;
    double load_ratio = 0.0;            // the pinion's rigid-motion ratio: the speed a mesh load's terms take
  };
  struct Spring {  // a shaft or a bearing row
    double k, c;
    Weights phi;
    std::vector<double> a_force;
    double offset = 0.0;  // the deflection at which it carries no force (a planet pin's position error)
  };
  struct TorqueLoad {
    int body;
    double T0, Cv, Ca, ratio;
    std::vector<double> a_torque;  // eta'' per unit torque at the body
  };
  std::vector<double> a_rigid_;  // eta'' per unit task acceleration (zero for the mean drive)
  struct ForceLoad {
    int mesh;
    double F0, Cv, Ca;
  };

  // the constructor's stages, in order
  struct Build;                       // what they hand on (drivetrain.cpp)
  void PlaceCoordinates(Build& bd);   // q: each body's angle, x and y on a bearing; the rigid mode
  void Connect(Build& bd);            // every connection's row of D: meshes, shafts, bearings
  void RigidFromRows(const Build& bd);  // a planetary structure's rigid mode: the null space of D
  void ChooseCoordinates(Build& bd);  // eta: the independent rows; q = r s + B eta, eta'' = A F
  void Couple(Build& bd);             // each connection's weights in eta, the eta'' of its force; the loads
  void PlaceActuators(Build& bd);     // each actuator's mesh or its torque's eta''
  void PhaseMeshes();                 // each mesh's rolling angle: its ratio and phasing offset
  void Linearise();                   // K and C in q, every mesh at k_m (modes, the tests)
  void SetInitialState();             // the static equilibrium at the task's start; x_bias

  MeshState Kin(std::span<const double> x, int m) const;
  static double Input(const HeldInput& held, std::size_t i) { return i == 0 ? held.F_c_N : held.more[i - 1]; }
  // delta'' of the mesh per unit line-of-action force on it (its torque pair): 1 / its mass
  // under the drive, the split reference's and an impact's
  static double PairResponse(const MeshSlot& s) {
    double own = 0.0;
    for (const auto& [i, c] : s.delta.w) own += c * s.a_pair[i];
    return own;
  }
  StateVector Equilibrium(double s0, double w0) const;
  double LoadForce(int m, double omega_pinion) const;  // the line-of-action loads on mesh m

  DrivetrainParams p_;
  Task task_;
  std::vector<TaskSegment> segments_;
  std::vector<double> stage_accel_;
  LoadDisturbance no_disturbance_;
  std::size_t n_q_ = 0, n_eta_ = 0;
  std::vector<int> theta_dof_, x_dof_;  // per body: its q index (x_dof_ -1 without a bearing)
  std::vector<double> rigid_;           // r in q
  std::vector<std::vector<double>> B_;  // n_q x n_eta
  std::vector<CoordinateKind> kinds_;
  std::vector<MeshSlot> meshes_;
  std::vector<Spring> shafts_, bearings_;
  std::vector<TorqueLoad> torque_loads_;
  struct ActuatorSlot {
    int mesh = -1;                 // a line-of-action actuator: its force joins the mesh's loads
    std::vector<double> a_torque;  // a torque actuator: eta'' per N m at its body
  };
  std::vector<ActuatorSlot> actuators_;
  std::vector<double> mesh_bias_m_;
  bool split_input_ = true;  // the first input is the controlled mesh's line-of-action force
  std::vector<ForceLoad> force_loads_;
  int controlled_ = 0;
  bool single_ = false;  // one mesh, one coordinate: the paper's pair
  StateVector x0_;
  double x_bias_m_ = 0.0;
  LinearDrivetrain linear_;
};

}  // namespace gearilc
