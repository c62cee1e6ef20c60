#pragma once
// One mesh of the paper (Eq. 5-14) between two bodies, given its kinematics: the pinion's
// mean angle and speed (theta_avg, omega_avg: the task's rigid motion at the pinion) and
// the relative displacement and velocity along its line of action (x_rel, v_rel, bias
// included). Stiffness (harmonics | table | iso6336) with its floor, TE, backlash, the
// contact law and damping, the four switching surfaces, their directions and transitions,
// all in a fixed mode. The paper's pair (plant.hpp) is one of these between two inertias;
// a drivetrain holds one per mesh.

#include <memory>
#include <optional>

#include "gearilc/model/contact_law.hpp"
#include "gearilc/model/hybrid_system.hpp"
#include "gearilc/model/mesh.hpp"
#include "gearilc/model/mesh_stiffness.hpp"
#include "gearilc/model/params.hpp"
#include "gearilc/model/transmission_error.hpp"

namespace gearilc {

// the kinematics a mesh sees: x_rel and v_rel along its line of action, the rigid angle
// and speed of its pinion
using MeshKinematics = MeshState;

// what relates a mesh model's parameters to each other: the stiffness model's table or ISO
// 6336 data, the TE table; the key path of the section it was read from, or nullopt
std::optional<Invalid> CheckMeshModel(const GearParams& gear);

class MeshModel {
 public:
  // gear: the mesh's parameters with the switched-off terms applied (ApplyTerms); only its
  // geometry, stiffness, TE, backlash, contact law and damping are read
  // angle_sums: the harmonic stiffness from the TE phase's sin and cos by angle sums, no libm
  // call per harmonic (a drivetrain's meshes); false: Eq. 6 term by term, the paper's bits
  explicit MeshModel(const GearParams& gear, bool angle_sums = false);

  const GearParams& gear() const { return gear_; }
  const Derived& derived() const { return derived_; }
  const ContactLaw& law() const { return *law_; }
  bool dead_zone() const { return dead_zone_; }
  bool single_te() const { return te_.single_term(); }  // only the order-1 TE term

  // e and its rate
  void Te(double theta_avg, double omega_avg, double* e, double* e_rate) const;
  // the mode of a state from the reference law (used once at t = 0)
  Mode Classify(const MeshKinematics& k) const;
  // the gap delta + e's rates: x_gap = x_rel - e and its rate (Eq. 12 before the flank sign)
  void Gap(const MeshKinematics& k, double* x_gap, double* x_gap_rate) const;
  // the mesh force and its pieces in a fixed mode, with no sign test on the state
  double Force(const MeshKinematics& k, const Mode& mode, double* k_t, double* x_gap, double* x_gap_rate,
               double* trial) const;
  // witness values of the four surfaces (inactive ones a constant 1)
  void Witnesses(const MeshKinematics& k, const Mode& mode, PerSurface<double>* g) const;
  PerSurface<Direction> Directions(const Mode& mode) const;
  // precedence: dead zone first
  Mode Transition(const Mode& mode, const Crossings& crossed) const;
  // the rate of delta (Eq. 12) on a flank: s (v_rel - e_dot), > 0 approaching
  double ApproachVelocity(const MeshKinematics& k, Flank flank) const;
  // the mesh's observables (x_gap, rate, e, k_t, F_n, F_mesh, I_c, s_c; not F_load or F_c)
  void Observe(const MeshKinematics& k, const Mode& mode, Observation* o) const;

 private:
  GearParams gear_;
  Derived derived_;
  std::shared_ptr<const ContactLaw> law_;
  MeshStiffness stiffness_;
  TransmissionError te_;
  double k_floor_N_per_m_;
  bool dead_zone_;       // the law tracks a dead zone at this b_half
  bool floor_possible_;  // false when no harmonic mix can reach the floor
  int te_slot_ = 0;      // its entry of the per-thread TE sin/cos cache
  bool angle_sums_ = false;
  // k_raw at a state (Eq. 6 at the phase of Eq. 5)
  double RawStiffness(const MeshKinematics& k) const;
};

}  // namespace gearilc
