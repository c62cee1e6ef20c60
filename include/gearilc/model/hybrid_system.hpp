#pragma once
// The hybrid system the integrators see: a state of any size in (position, velocity)
// pairs whose last pair is the task's rigid angle and speed, one contact mode per mesh
// that is fixed between events, the right-hand side in those modes, and the switching
// surfaces as named witnesses (four per mesh) with the direction each is watched in and
// the mode change its crossing causes. The segment driver and the steppers depend on this
// alone; the paper's pair (plant.hpp) and a drivetrain of N bodies and M meshes
// (drivetrain.hpp) are two of its models. Nothing here tests a sign that could flip inside
// an integration step.

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "gearilc/model/disturbance.hpp"
#include "gearilc/model/params.hpp"

namespace gearilc {

// a state of any size: (position, velocity) pairs, the rigid (task) angle and speed last
using StateVector = std::vector<double>;

// which side of the dead zone the gap is on
enum class Flank : int { kNegative = -1, kNone = 0, kPositive = 1 };

// contact mode, constant on each integration segment
struct Mode {
  Flank flank = Flank::kNone;  // kNone: inside the dead zone (I_c = 0)
  bool clipped = false;        // in contact but the trial force is tensile: F_n = 0 (I_c = 1)
  bool floored = false;        // k_raw below k_min: k_t = k_min
  bool operator==(const Mode&) const = default;
  int I_c() const { return flank == Flank::kNone ? 0 : 1; }
};

// the switching surfaces; each one's witness is continuous in the state
enum class Surface : int {
  kUpperGap = 0,    // x_gap - b_half   (positive flank boundary)
  kLowerGap = 1,    // x_gap + b_half   (negative flank boundary)
  kTrialForce = 2,  // k_t delta + c delta_dot  (unilateral clip, in contact only)
  kFloor = 3,       // k_raw - k_min   (stiffness floor)
};
inline constexpr int kNumSurfaces = 4;
inline constexpr std::array<Surface, kNumSurfaces> kSurfaces = {Surface::kUpperGap, Surface::kLowerGap,
                                                                 Surface::kTrialForce, Surface::kFloor};
const char* SurfaceName(Surface s);  // "upper_gap", "lower_gap", "trial_force", "stiffness_floor"

// one value per surface, indexed by the surface
template <class T>
struct PerSurface {
  std::array<T, kNumSurfaces> values{};
  T& operator[](Surface s) { return values[static_cast<std::size_t>(s)]; }
  const T& operator[](Surface s) const { return values[static_cast<std::size_t>(s)]; }
  bool operator==(const PerSurface&) const = default;
};
using Crossings = PerSurface<bool>;
inline bool Any(const Crossings& c) {
  for (bool b : c.values)
    if (b) return true;
  return false;
}

// the crossing of a witness that matters in a mode
enum class Direction : int { kFalling = -1, kInactive = 0, kRising = 1 };

// kinds of located events, as written to the event table
enum class EventKind : int {
  kContactLoss = 0,    // contact -> dead zone
  kReengagement = 1,   // dead zone -> contact, same flank as the last contact
  kFlankSwitch = 2,    // dead zone -> contact on the other flank
  kTensileRelease = 3,  // in contact, trial force falls to zero: clipped
  kForceRecovery = 4,   // clipped -> force carrying again
  kFloorEnter = 5,      // stiffness reaches k_min
  kFloorExit = 6,
  kStageSwitch = 7,     // task stage change (stop time)
};
inline constexpr int kNumEventKinds = 8;
const char* EventKindName(EventKind kind);

// the most actuators a model takes: the first one's input and kMaxInputs - 1 more
inline constexpr int kMaxInputs = 8;

// what is held constant on a sample: the first actuator's input (the line-of-action force of
// Eq. 18 by default; N, or N m for a torque actuator), for speed-channel controllers an
// acceleration added to the prescribed a_cmd (Eq. 15), and the further actuators' inputs in
// their SI units (drivetrain.hpp, DrivetrainActuator)
struct HeldInput {
  double F_c_N = 0.0;
  double a_extra_rad_per_s2 = 0.0;
  std::array<double, kMaxInputs - 1> more{};
  bool operator==(const HeldInput&) const = default;
};

// what is fixed on one integration segment besides the mode: the piece of the speed task
// (Task::Segments) and the piecewise-constant part of F_dist (steps, pulses) in force on it
struct Piece {
  int stage = 0;
  double F_dist_N = 0.0;
};

// everything observable at one instant, in SI units
struct Observation {
  double x_gap_m, x_gap_rate_m_per_s, e_m, k_t_N_per_m, F_n_N, F_mesh_N, F_load_N, F_c_N;
  int I_c, s_c;
};

// one contact mode per mesh, in the model's mesh order
using Modes = std::vector<Mode>;

// a witness: which mesh and which of its surfaces; index = 4 mesh + surface
struct Witness {
  int mesh = 0;
  Surface surface = Surface::kUpperGap;
  std::string name;  // "upper_gap" for one mesh, "stage1.upper_gap" in a drivetrain
};
inline std::size_t WitnessIndex(int mesh, Surface s) {
  return static_cast<std::size_t>(mesh) * kNumSurfaces + static_cast<std::size_t>(s);
}

// the unit of a (position, velocity) pair: picks the absolute tolerances of its two entries
enum class CoordinateKind : int {
  kLength = 0,  // m and m/s: atol_x, atol_v (a mesh deflection, a bearing translation)
  kAngle = 1,   // rad and rad/s: atol_theta, atol_omega (the task angle and speed)
  kTwist = 2,   // rad and rad/s: atol_twist, atol_twist_rate (a shaft's twist: small, like a deflection)
};

// k(t) of a split reference oscillator along the task (input_response.hpp; empty terms: the
// mean alone)
struct ReferenceStiffness {
  struct Term {
    int order = 1;
    double amplitude_N_per_m = 0.0, phase_rad = 0.0;
  };
  // the task's rigid angle, piecewise quadratic: from t_begin_s, theta + omega d + accel d^2 / 2
  struct Piece {
    double t_begin_s = 0.0, theta_rad = 0.0, omega_rad_per_s = 0.0, accel_rad_per_s2 = 0.0;
  };
  double teeth = 0.0;             // Z: the phase is Z (theta + offset)
  double angle_offset_rad = 0.0;  // the bias's share of the phase, x_bias / (r_bp + r_bg)
  double omega_max_rad_per_s = 0.0;  // |theta_task'| over the task (the series' check)
  std::vector<Term> terms;
  std::vector<Piece> task;
  bool empty() const { return terms.empty() || task.empty(); }
};

// the linear reference the held line-of-action force is split off with (input_response.hpp):
// the oscillator m x'' + c x' + k x = F of the controlled mesh, and the direction of the
// state the held force moves (x = z + direction x_c in positions, v_c in velocities); for
// the paper's pair it is x_rel alone with coefficient 1. m_kg = 0: the first input has no
// such reference (a torque actuator), and the driver integrates direct coordinates
struct SplitReference {
  double m_kg = 0.0, k_N_per_m = 0.0, c_N_s_per_m = 0.0;
  std::vector<std::pair<std::size_t, double>> direction;  // (pair index, coefficient), nonzero only
  // the mesh's stiffness along the task, for a reference that follows it (empty: the mean)
  ReferenceStiffness along;
};

// what the driver logs at a located switch of one mesh: the approach velocity on the flank
// struck and the impact energy m delta_dot^2 / 2 with the mesh's effective mass
struct Impact {
  double approach_velocity_m_per_s = 0.0;
  double impact_energy_J = 0.0;
};

struct Trace;

// what a controller sees of the controlled mesh: its displacement and velocity along the
// line of action (bias included) and the task's rigid angle and speed at its pinion
struct MeshState {
  double x_rel_m = 0.0, v_rel_m_per_s = 0.0, theta_avg_rad = 0.0, omega_avg_rad_per_s = 0.0;
};

class HybridSystem {
 public:
  virtual ~HybridSystem() = default;

  // sizes: states (2 per pair), meshes (4 witnesses each)
  virtual std::size_t size() const = 0;
  virtual std::size_t mesh_count() const = 0;
  std::size_t witness_count() const { return kNumSurfaces * mesh_count(); }
  // the kind of each (position, velocity) pair, size() / 2 entries
  virtual std::vector<CoordinateKind> Kinds() const = 0;
  // the witnesses, in index order
  std::vector<Witness> Witnesses() const;
  virtual std::string MeshName(int mesh) const = 0;

  virtual const Task& task() const = 0;
  virtual const std::vector<TaskSegment>& task_segments() const = 0;
  virtual const LoadDisturbance& disturbance() const = 0;

  // initial state of every trial (Eq. 16 at every mesh) and its modes (the reference law)
  virtual StateVector InitialState() const = 0;
  virtual Modes ClassifyModes(std::span<const double> x) const = 0;

  // right-hand side at t in fixed modes; the piece fixes a_cmd and the stepwise F_dist, held
  // is the input of the sample (a force on the controlled mesh's line of action)
  virtual void Rhs(double t, std::span<const double> x, const Modes& modes, const Piece& piece, const HeldInput& held,
                   std::span<double> dxdt) const = 0;
  // witness values (inactive ones a constant 1) and watched directions, witness_count() each
  virtual void EvalWitnesses(std::span<const double> x, const Modes& modes, std::span<double> g) const = 0;
  virtual void Directions(const Modes& modes, std::span<Direction> dir) const = 0;
  // the mesh's mode after its surfaces crossed
  virtual Mode Transition(int mesh, const Mode& mode, const Crossings& crossed) const = 0;
  // at a located contact on a flank of a mesh
  virtual Impact ImpactAt(std::span<const double> x, int mesh, Flank flank) const = 0;

  // the controlled mesh: its reference for the split coordinates, its state, its bias
  // (Eq. 16-17) and G_yu, and the radii of the torques a line-of-action force makes at its
  // two bodies (r F)
  virtual SplitReference Reference() const = 0;
  virtual MeshState Controlled(std::span<const double> x) const = 0;
  virtual double x_bias_m() const = 0;
  virtual double G_yu_kN_per_um() const = 0;
  virtual std::pair<double, double> ControlledRadii() const = 0;
  // the actuators the model takes (HeldInput: the first and the more); the paper's pair has
  // its one line-of-action channel
  virtual std::size_t input_count() const { return 1; }
  // the line-of-action force (N) the held inputs apply on the controlled mesh: the flat trace's
  // F_c and the shaft torques from it; the pair's one input is that force
  virtual double ControlledForce(const HeldInput& held) const { return held.F_c_N; }

  // append the sample at t to a trace (the controlled mesh's signals in its flat columns,
  // and in a drivetrain every mesh, body and shaft); F_c_N is the applied input
  virtual void Record(double t, std::span<const double> x, const Modes& modes, double F_c_N, Trace* trace) const = 0;
  virtual void ReserveRecord(std::size_t n, Trace* trace) const = 0;

  // one line naming the state and the modes, for a failure report
  virtual std::string Describe(std::span<const double> x, const Modes& modes) const = 0;
};

// kind of a mode change of one mesh; last_flank is the flank of its previous contact
EventKind KindOf(const Mode& from, const Mode& to, Flank last_flank, Surface surface);

}  // namespace gearilc
