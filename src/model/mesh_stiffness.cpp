#include "gearilc/model/mesh_stiffness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "gearilc/model/iso6336.hpp"

namespace gearilc {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}  // namespace

static iso6336::SpurGeometry IsoGeometryOf(const GearParams& g) {
  iso6336::SpurGeometry s;
  s.module_m = g.module_m;
  s.teeth_pinion = g.teeth_pinion;
  s.teeth_gear = g.teeth_gear;
  s.pressure_angle_rad = g.pressure_angle_rad;
  s.face_width_m = g.iso.face_width_m;
  s.addendum_coeff_pinion = g.iso.addendum_coeff_pinion;
  s.addendum_coeff_gear = g.iso.addendum_coeff_gear;
  s.dedendum_coeff = g.iso.dedendum_coeff;
  s.profile_shift_pinion = g.iso.profile_shift_pinion;
  s.profile_shift_gear = g.iso.profile_shift_gear;
  s.youngs_modulus_pinion_Pa = g.iso.youngs_modulus_pinion_Pa;
  s.youngs_modulus_gear_Pa = g.iso.youngs_modulus_gear_Pa;
  s.poisson_ratio_pinion = g.iso.poisson_ratio_pinion;
  s.poisson_ratio_gear = g.iso.poisson_ratio_gear;
  s.rim_factor = g.iso.rim_factor;
  // the small-load correction from the static load: F_t = F_bt cos(alpha) at the reference
  // circle, K_A = 1 (the load's own dynamics are what gearsim computes)
  s.line_load_N_per_m = std::fabs(g.static_load_N) * std::cos(g.pressure_angle_rad) / g.iso.face_width_m;
  return s;
}

MeshStiffness::MeshStiffness(const GearParams& g) : model_(g.stiffness_model) {
  switch (model_) {
    case StiffnessModel::kHarmonics: {
      k_mean_ = g.mesh_stiffness_N_per_m;
      harmonics_ = g.harmonics;
      for (const auto& h : g.harmonics) {
        cos_phase_.push_back(std::cos(h.phase_rad));
        sin_phase_.push_back(std::sin(h.phase_rad));
        max_order_ = std::max(max_order_, std::abs(h.order));
      }
      double swing = 0.0;
      for (const auto& h : g.harmonics) swing += std::fabs(h.amplitude_N_per_m);
      min_ = g.mesh_stiffness_N_per_m - swing;
      break;
    }
    case StiffnessModel::kTable:
      table_ = PeriodicCurve(g.stiffness_table, kTwoPi, g.stiffness_interpolation);
      min_ = table_.Min();
      break;
    case StiffnessModel::kIso6336: {
      const auto k = iso6336::Compute(IsoGeometryOf(g));
      iso_.emplace(k, g.iso.ramp_fraction, g.iso.phase_offset_rad);
      min_ = iso_->Min_N_per_m();
      break;
    }
  }
}

double MeshStiffness::Raw(double phi) const {
  switch (model_) {
    case StiffnessModel::kHarmonics: {
      // Eq. 6 term by term in mesh.hpp's order, so the paper's model keeps its bits
      double k = k_mean_;
      for (const auto& h : harmonics_) k += h.amplitude_N_per_m * std::cos(h.order * phi + h.phase_rad);
      return k;
    }
    case StiffnessModel::kTable: return table_.Value(phi);
    case StiffnessModel::kIso6336: return (*iso_)(phi);
  }
  return 0.0;
}

bool MeshStiffness::RawFromUnit(double c, double s, double* k) const {
  if (model_ != StiffnessModel::kHarmonics || max_order_ > kMaxSumOrder) return false;
  // cos and sin of n phi for n = 0 .. max order: powers of (c + i s)
  double cn[kMaxSumOrder + 1], sn[kMaxSumOrder + 1];
  cn[0] = 1.0, sn[0] = 0.0;
  for (int n = 1; n <= max_order_; ++n) {
    cn[n] = cn[n - 1] * c - sn[n - 1] * s;
    sn[n] = sn[n - 1] * c + cn[n - 1] * s;
  }
  double sum = k_mean_;
  for (std::size_t i = 0; i < harmonics_.size(); ++i) {
    const int n = std::abs(harmonics_[i].order);
    const double sin_n = harmonics_[i].order < 0 ? -sn[n] : sn[n];
    // cos(n phi + psi) = cos(n phi) cos psi - sin(n phi) sin psi
    sum += harmonics_[i].amplitude_N_per_m * (cn[n] * cos_phase_[i] - sin_n * sin_phase_[i]);
  }
  *k = sum;
  return true;
}

double ModelMeanStiffness(const GearParams& g) {
  switch (g.stiffness_model) {
    case StiffnessModel::kHarmonics: return g.mesh_stiffness_N_per_m;
    case StiffnessModel::kTable:
      return PeriodicCurve(g.stiffness_table, kTwoPi, g.stiffness_interpolation).Mean();
    case StiffnessModel::kIso6336: return iso6336::Compute(IsoGeometryOf(g)).mesh_N_per_m;
  }
  return g.mesh_stiffness_N_per_m;
}

ReferenceStiffness StiffnessAlongTask(const GearParams& g, const Derived& d, double bias_m,
                                      const std::vector<TaskSegment>& task, double horizon_s, double ratio,
                                      double offset_rad) {
  ReferenceStiffness a;
  if (g.stiffness_model != StiffnessModel::kHarmonics || g.harmonics.empty()) return a;
  a.teeth = g.teeth_pinion;
  a.angle_offset_rad = offset_rad + bias_m / (d.base_radius_pinion_m + d.base_radius_gear_m);
  for (const auto& h : g.harmonics) a.terms.push_back({h.order, h.amplitude_N_per_m, h.phase_rad});
  for (std::size_t i = 0; i < task.size(); ++i) {
    const TaskSegment& s = task[i];
    a.task.push_back({s.t_begin_s, ratio * s.angle0_rad, ratio * s.speed0_rad_per_s, ratio * s.accel_rad_per_s2});
    const double t_next = i + 1 < task.size() ? task[i + 1].t_begin_s : horizon_s;
    const double w_end = s.speed0_rad_per_s + s.accel_rad_per_s2 * (t_next - s.t_begin_s);
    a.omega_max_rad_per_s =
        std::max({a.omega_max_rad_per_s, std::fabs(ratio * s.speed0_rad_per_s), std::fabs(ratio * w_end)});
  }
  return a;
}

std::optional<std::string> CheckIsoModel(const GearParams& g) {
  const auto geometry = IsoGeometryOf(g);
  if (auto bad = geometry.Check()) return bad;
  const iso6336::PeriodShape shape(iso6336::Compute(geometry), g.iso.ramp_fraction, g.iso.phase_offset_rad);
  return shape.Check();
}

std::optional<TableProblem> CheckStiffnessTable(const std::vector<CurvePoint>& t) {
  if (auto bad = PeriodicCurve::CheckPoints(t, kTwoPi)) return bad;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (!(t[i].y > 0.0)) return TableProblem{i, 1, "the stiffness must be positive"};
  return std::nullopt;
}

}  // namespace gearilc
