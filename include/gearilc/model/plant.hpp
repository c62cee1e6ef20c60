#pragma once
// The paper's plant: state x = [x_rel, v_rel, theta_avg, omega_avg] (Eq. 1), one mesh
// (mesh_model.hpp) between two inertias in the hybrid coordinates of the article, the
// right-hand side in a fixed mode (Eq. 4). It is one model of the HybridSystem the
// integrators see (hybrid_system.hpp), kept in the article's own arithmetic so its numbers
// stay what they are; a drivetrain (drivetrain.hpp) is the general one.

#include <array>
#include <memory>
#include <string>

#include "gearilc/model/hybrid_system.hpp"
#include "gearilc/model/mesh_model.hpp"

namespace gearilc {

using State = std::array<double, 4>;  // x_rel [m], v_rel [m/s], theta_avg [rad], omega_avg [rad/s]

class Plant final : public HybridSystem {
 public:
  // gear: parameters with the switched-off terms already applied (see ApplyTerms)
  Plant(const GearParams& gear, const Task& task);

  const GearParams& gear() const { return mesh_.gear(); }
  const Derived& derived() const { return mesh_.derived(); }
  const ContactLaw& law() const { return mesh_.law(); }
  const MeshModel& mesh() const { return mesh_; }

  // initial state of every trial (Eq. 16)
  State InitialState4() const;
  // the mode a state is in, from the reference law (used once at t = 0)
  Mode ClassifyMode(const State& x) const { return mesh_.Classify(Kin(x)); }

  // right-hand side at t in a fixed mode; the piece fixes a_cmd and the stepwise F_dist, held
  // is the input of the sample
  void Rhs(double t, const State& x, const Mode& mode, const Piece& piece, const HeldInput& held, State* dxdt) const;

  // witness values of all surfaces in mode (inactive ones return a constant 1)
  void Witnesses(const State& x, const Mode& mode, PerSurface<double>* g) const { mesh_.Witnesses(Kin(x), mode, g); }
  using HybridSystem::Witnesses;
  // the crossing direction watched for each surface in mode
  PerSurface<Direction> Directions(const Mode& mode) const { return mesh_.Directions(mode); }
  // mode after the given surfaces were crossed (precedence: dead zone first)
  Mode Transition(const Mode& mode, const Crossings& crossed) const { return mesh_.Transition(mode, crossed); }
  // event kind of a mode change; last_flank is the flank of the previous contact
  static EventKind KindOf(const Mode& from, const Mode& to, Flank last_flank, Surface surface) {
    return gearilc::KindOf(from, to, last_flank, surface);
  }
  // the rate of delta (Eq. 12) on a flank at state x: s (v_rel - e_dot), > 0 approaching
  double ApproachVelocity(const State& x, Flank flank) const { return mesh_.ApproachVelocity(Kin(x), flank); }

  // observables at t in mode (consistent with the mode's force law, not a re-test of signs);
  // F_load includes F_dist (Eq. 3), its steps taken as in force from their edge on
  Observation Observe(double t, const State& x, const Mode& mode, double F_c_N) const;

  // the HybridSystem: four states, one mesh
  std::size_t size() const override { return 4; }
  std::size_t mesh_count() const override { return 1; }
  std::vector<CoordinateKind> Kinds() const override { return {CoordinateKind::kLength, CoordinateKind::kAngle}; }
  std::string MeshName(int) const override { return "mesh"; }
  const Task& task() const override { return task_; }
  const std::vector<TaskSegment>& task_segments() const override { return segments_; }
  const LoadDisturbance& disturbance() const override { return dist_; }
  StateVector InitialState() const override;
  Modes ClassifyModes(std::span<const double> x) const override { return {ClassifyMode(ToState(x))}; }
  void Rhs(double t, std::span<const double> x, const Modes& modes, const Piece& piece, const HeldInput& held,
           std::span<double> dxdt) const override;
  void EvalWitnesses(std::span<const double> x, const Modes& modes, std::span<double> g) const override;
  void Directions(const Modes& modes, std::span<Direction> dir) const override;
  Mode Transition(int, const Mode& mode, const Crossings& crossed) const override { return Transition(mode, crossed); }
  Impact ImpactAt(std::span<const double> x, int mesh, Flank flank) const override;
  SplitReference Reference() const override;
  MeshState Controlled(std::span<const double> x) const override { return {x[0], x[1], x[2], x[3]}; }
  double x_bias_m() const override { return derived().x_bias_m; }
  double G_yu_kN_per_um() const override { return derived().G_yu_kN_per_um; }
  std::pair<double, double> ControlledRadii() const override {
    return {derived().base_radius_pinion_m, derived().base_radius_gear_m};
  }
  void Record(double t, std::span<const double> x, const Modes& modes, double F_c_N, Trace* trace) const override;
  void ReserveRecord(std::size_t n, Trace* trace) const override;
  std::string Describe(std::span<const double> x, const Modes& modes) const override;

 private:
  static State ToState(std::span<const double> x) { return {x[0], x[1], x[2], x[3]}; }
  static MeshKinematics Kin(const State& x) { return {x[0], x[1], x[2], x[3]}; }

  MeshModel mesh_;
  Task task_;
  LoadDisturbance dist_;
  std::vector<TaskSegment> segments_;
  std::vector<double> stage_accel_;
};

// the paper's state and mode in one line: "state x_rel = ... um, ...; mode flank +1"
std::string DescribePairState(const State& x, const Mode& mode);

}  // namespace gearilc
