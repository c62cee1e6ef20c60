#include "gearilc/model/mesh_model.hpp"

#include <atomic>
#include <cmath>
#include <limits>

namespace gearilc {

namespace {
// sin and cos of the TE phase, remembered for the next call with the same phase: the
// corrector's iterates at one time and the witnesses after the step mostly share theta, so
// most calls are answered without libm; the same argument gives the same bits. One entry
// per mesh slot, so the meshes of a drivetrain do not evict each other.
constexpr int kTeSlots = 16;
std::atomic<int> next_te_slot{0};

void TeSinCos(int slot, double phi_e, double* s, double* c) {
  struct Entry {
    double phase = std::numeric_limits<double>::quiet_NaN(), s = 0.0, c = 1.0;
  };
  thread_local Entry cache[kTeSlots];
  Entry& e = cache[slot];
  if (!(phi_e == e.phase)) {
    e.phase = phi_e;
    e.s = std::sin(phi_e);
    e.c = std::cos(phi_e);
  }
  *s = e.s;
  *c = e.c;
}
}  // namespace

MeshModel::MeshModel(const GearParams& gear, bool angle_sums)
    : gear_(gear), derived_(ComputeDerived(gear)), law_(MakeContactLaw(gear.contact_law)), stiffness_(gear_), te_(gear_),
      angle_sums_(angle_sums && stiffness_.SumsByAngles()) {
  k_floor_N_per_m_ = mesh::StiffnessFloor(gear_);
  dead_zone_ = law_->HasDeadZone(gear_.half_backlash_m);
  // the floor can only be reached if the model can pull k_raw down to k_min
  floor_possible_ = stiffness_.Min() <= k_floor_N_per_m_;
  te_slot_ = next_te_slot.fetch_add(1, std::memory_order_relaxed) % kTeSlots;
}

double MeshModel::RawStiffness(const MeshKinematics& k) const {
  const double phi_k = mesh::StiffnessPhase(gear_, derived_, k.theta_avg_rad, k.x_rel_m);
  if (!angle_sums_) return stiffness_.Raw(phi_k);
  // phi_k = phi_e + d, d = Z_p x_rel / (r_p + r_g) (Eq. 5): the rotation of the TE phase's
  // remembered sin and cos by d, then the harmonics by angle sums
  double s_e, c_e;
  TeSinCos(te_slot_, mesh::TePhase(gear_, k.theta_avg_rad), &s_e, &c_e);
  const double d = gear_.teeth_pinion * (k.x_rel_m / (derived_.base_radius_pinion_m + derived_.base_radius_gear_m));
  double cd, sd;
  if (std::fabs(d) < 0.125) {
    // Taylor to d^11 and d^12 in Horner form: the first term left out is below 3e-22 at |d| = 0.125
    constexpr double s3 = -1.0 / 6, s5 = 1.0 / 120, s7 = -1.0 / 5040, s9 = 1.0 / 362880, s11 = -1.0 / 39916800;
    constexpr double c2 = -1.0 / 2, c4 = 1.0 / 24, c6 = -1.0 / 720, c8 = 1.0 / 40320, c10 = -1.0 / 3628800,
                     c12 = 1.0 / 479001600;
    const double d2 = d * d;
    sd = d * (1 + d2 * (s3 + d2 * (s5 + d2 * (s7 + d2 * (s9 + d2 * s11)))));
    cd = 1 + d2 * (c2 + d2 * (c4 + d2 * (c6 + d2 * (c8 + d2 * (c10 + d2 * c12)))));
  } else {
    sd = std::sin(d), cd = std::cos(d);
  }
  double raw;
  if (stiffness_.RawFromUnit(c_e * cd - s_e * sd, s_e * cd + c_e * sd, &raw)) return raw;
  return stiffness_.Raw(phi_k);
}

void MeshModel::Te(double theta, double omega, double* e, double* e_rate) const {
  if (te_.single_term()) {
    *e = mesh::Te(gear_, theta);
    *e_rate = mesh::TeRate(gear_, theta, omega);
    return;
  }
  double de;
  te_.Eval(theta, e, &de);
  *e_rate = de * omega;
}

// reference classification from the paper's sign tests (only used where no event tells)
Mode MeshModel::Classify(const MeshKinematics& k) const {
  Mode m;
  double e, e_rate;
  Te(k.theta_avg_rad, k.omega_avg_rad_per_s, &e, &e_rate);
  const double x_gap = k.x_rel_m - e;
  const double x_gap_rate = k.v_rel_m_per_s - e_rate;
  const double b = gear_.half_backlash_m;
  const double k_raw = RawStiffness(k);
  m.floored = floor_possible_ && k_raw < k_floor_N_per_m_;
  if (!dead_zone_) {
    m.flank = Flank::kPositive;  // one smooth two-sided law: no dead zone to track
    return m;
  }
  if (x_gap > b) m.flank = Flank::kPositive;
  else if (x_gap < -b) m.flank = Flank::kNegative;
  if (m.flank != Flank::kNone && law_->Clips()) {
    const double k_t = m.floored ? k_floor_N_per_m_ : k_raw;
    double trial = 0.0;
    law_->Force(static_cast<double>(m.flank), false, x_gap, x_gap_rate, k_t, b, gear_.contact_damping_N_s_per_m,
                &trial);
    m.clipped = trial < 0.0;
  }
  return m;
}


void MeshModel::Gap(const MeshKinematics& k, double* x_gap, double* x_gap_rate) const {
  const double theta = k.theta_avg_rad, omega = k.omega_avg_rad_per_s;
  const double phi_e = mesh::TePhase(gear_, theta);
  double sin_e, cos_e;
  TeSinCos(te_slot_, phi_e, &sin_e, &cos_e);
  *x_gap = k.x_rel_m - gear_.te_amplitude_m * sin_e;
  *x_gap_rate = k.v_rel_m_per_s - gear_.te_amplitude_m * gear_.teeth_pinion * omega * cos_e;
  if (!te_.single_term()) {
    double e, de;
    te_.Extra(theta, &e, &de);
    *x_gap -= e;
    *x_gap_rate -= de * omega;
  }
}

// the mesh force of a fixed mode, with no sign test on the state
double MeshModel::Force(const MeshKinematics& k, const Mode& mode, double* k_t, double* x_gap, double* x_gap_rate,
                        double* trial) const {
  Gap(k, x_gap, x_gap_rate);
  *k_t = mode.floored ? k_floor_N_per_m_ : RawStiffness(k);
  *trial = 0.0;
  if (mode.flank == Flank::kNone) return 0.0;
  return law_->Force(static_cast<double>(mode.flank), mode.clipped, *x_gap, *x_gap_rate, *k_t,
                     gear_.half_backlash_m, gear_.contact_damping_N_s_per_m, trial);
}

double MeshModel::ApproachVelocity(const MeshKinematics& k, Flank flank) const {
  double e, e_rate;
  Te(k.theta_avg_rad, k.omega_avg_rad_per_s, &e, &e_rate);
  return static_cast<double>(flank) * (k.v_rel_m_per_s - e_rate);
}

// witness values: active surfaces give their function, inactive ones a constant; the
// stiffness is evaluated only where a surface needs it (the trial force, the floor)
void MeshModel::Witnesses(const MeshKinematics& k, const Mode& mode, PerSurface<double>* g) const {
  const auto dir = Directions(mode);
  auto on = [&](Surface s) { return dir[s] != Direction::kInactive; };
  double k_t, x_gap, x_gap_rate, trial = 0.0;
  if (on(Surface::kTrialForce)) Force(k, mode, &k_t, &x_gap, &x_gap_rate, &trial);
  else Gap(k, &x_gap, &x_gap_rate);
  const double b = gear_.half_backlash_m;
  (*g)[Surface::kUpperGap] = on(Surface::kUpperGap) ? x_gap - b : 1.0;
  (*g)[Surface::kLowerGap] = on(Surface::kLowerGap) ? x_gap + b : 1.0;
  (*g)[Surface::kTrialForce] = on(Surface::kTrialForce) ? trial : 1.0;
  if (on(Surface::kFloor)) {
    (*g)[Surface::kFloor] = RawStiffness(k) - k_floor_N_per_m_;
  } else {
    (*g)[Surface::kFloor] = 1.0;
  }
}

// the crossing that matters for each surface, given the mode
PerSurface<Direction> MeshModel::Directions(const Mode& mode) const {
  PerSurface<Direction> d;  // all inactive
  if (dead_zone_) {
    if (mode.flank == Flank::kNone) {
      d[Surface::kUpperGap] = Direction::kRising;   // gap rises through +b_half: positive-flank contact
      d[Surface::kLowerGap] = Direction::kFalling;  // gap falls through -b_half: negative-flank contact
    } else if (mode.flank == Flank::kPositive) {
      d[Surface::kUpperGap] = Direction::kFalling;  // gap falls back into the dead zone
    } else {
      d[Surface::kLowerGap] = Direction::kRising;
    }
  }
  if (law_->Clips() && mode.flank != Flank::kNone)
    d[Surface::kTrialForce] = mode.clipped ? Direction::kRising : Direction::kFalling;
  if (floor_possible_) d[Surface::kFloor] = mode.floored ? Direction::kRising : Direction::kFalling;
  return d;
}

// mode after a located crossing; dead-zone boundaries take precedence over the clip
Mode MeshModel::Transition(const Mode& mode, const Crossings& crossed) const {
  Mode m = mode;
  const bool gap_crossed = crossed[Surface::kUpperGap] || crossed[Surface::kLowerGap];
  if (gap_crossed) {
    if (mode.flank == Flank::kNone) {
      m.flank = crossed[Surface::kUpperGap] ? Flank::kPositive : Flank::kNegative;
    } else if (gear_.half_backlash_m == 0.0) {
      // a dead zone of zero width: the gap passes straight onto the other flank
      m.flank = mode.flank == Flank::kPositive ? Flank::kNegative : Flank::kPositive;
    } else {
      m.flank = Flank::kNone;
    }
    // entering contact the trial force is c * delta_dot >= 0 by the crossing direction
    m.clipped = false;
  } else if (crossed[Surface::kTrialForce]) {
    m.clipped = !mode.clipped;
  }
  if (crossed[Surface::kFloor]) m.floored = !mode.floored;
  return m;
}

void MeshModel::Observe(const MeshKinematics& k, const Mode& mode, Observation* o) const {
  double trial;
  o->F_mesh_N = Force(k, mode, &o->k_t_N_per_m, &o->x_gap_m, &o->x_gap_rate_m_per_s, &trial);
  o->e_m = k.x_rel_m - o->x_gap_m;
  o->I_c = mode.I_c();
  if (!dead_zone_) {
    // reporting only: the flank of a two-sided law is the sign of the gap
    o->s_c = o->x_gap_m > 0 ? 1 : (o->x_gap_m < 0 ? -1 : 0);
    o->F_n_N = o->s_c * o->F_mesh_N;
  } else {
    o->s_c = static_cast<int>(mode.flank);
    o->F_n_N = o->s_c * o->F_mesh_N;
  }
}

std::optional<Invalid> CheckMeshModel(const GearParams& gear) {
  switch (gear.stiffness_model) {
    case StiffnessModel::kHarmonics: break;
    case StiffnessModel::kTable:
      if (gear.stiffness_table.empty())
        return Invalid{"stiffness.table_file", "stiffness.model is table, but no table was read"};
      if (auto bad = CheckStiffnessTable(gear.stiffness_table))
        return Invalid{"stiffness.table_file", "row " + std::to_string(bad->row + 1) + ": " + bad->message};
      break;
    case StiffnessModel::kIso6336:
      if (auto bad = CheckIsoModel(gear)) return Invalid{"stiffness.model", "ISO 6336: " + *bad};
      break;
  }
  if (!gear.te_table.empty())
    if (auto bad = CheckTeTable(gear.te_table))
      return Invalid{"transmission_error.table_file", "row " + std::to_string(bad->row + 1) + ": " + bad->message};
  return std::nullopt;
}

}  // namespace gearilc
