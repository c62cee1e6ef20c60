#pragma once
// The unclipped phase-domain mesh stiffness k_raw(phi_k) of Eq. 6-7 for the three models:
// the paper's Fourier harmonics, a table over one mesh period (from a loaded tooth contact
// analysis or FE, linear or periodic-spline interpolation), or ISO 6336-1 method B from the
// geometry, shaped by the single- and double-pair zones of the contact ratio. The floor of
// Eq. 7 applies to all of them in the plant.

#include <optional>
#include <string>
#include <vector>

#include "gearilc/model/hybrid_system.hpp"
#include "gearilc/model/iso6336.hpp"
#include "gearilc/model/params.hpp"
#include "gearilc/model/periodic_curve.hpp"

namespace gearilc {

class MeshStiffness {
 public:
  // gear: with ResolveStiffness applied (k_m is the period mean of the model)
  explicit MeshStiffness(const GearParams& gear);

  double Raw(double phi_k) const;
  // the harmonics' sum from cos and sin of phi_k by angle sums (no libm call); true when the
  // model is harmonics of orders up to kMaxSumOrder, otherwise false and *k untouched
  static constexpr int kMaxSumOrder = 16;
  bool RawFromUnit(double cos_phi, double sin_phi, double* k) const;
  bool SumsByAngles() const { return model_ == StiffnessModel::kHarmonics && max_order_ <= kMaxSumOrder; }
  // the smallest value over a period (the floor of Eq. 7 can only be reached below it)
  double Min() const { return min_; }

 private:
  double k_mean_ = 0.0;  // harmonics model: k_m and the terms of Eq. 6
  std::vector<StiffnessHarmonic> harmonics_;
  std::vector<double> cos_phase_, sin_phase_;  // of each harmonic's phase, for RawFromUnit
  int max_order_ = 0;                          // the highest |order| (RawFromUnit: up to kMaxSumOrder)
  StiffnessModel model_;
  PeriodicCurve table_;
  std::optional<iso6336::PeriodShape> iso_;
  double min_ = 0.0;
};

// the period mean k_m of the gear's stiffness model: stiffness.mean_N_per_m for the harmonics,
// the table's exact mean, ISO 6336's c_gamma_alpha b
double ModelMeanStiffness(const GearParams& gear);

// the harmonic stiffness (Eq. 6) along the task's rigid motion, for a split reference that
// follows it: its phase Z_p (ratio theta_task + offset_rad + bias_m / (r_bp + r_bg)) (Eq. 5 at
// the deflection bias_m); empty for a table or ISO 6336 stiffness or no harmonics
ReferenceStiffness StiffnessAlongTask(const GearParams& gear, const Derived& derived, double bias_m,
                                      const std::vector<TaskSegment>& task, double horizon_s, double ratio = 1.0,
                                      double offset_rad = 0.0);
// the ISO 6336 inputs: within the formulas' validity, a contact ratio in (1, 2), the ramps
// fitting their zones; a sentence, or nullopt
std::optional<std::string> CheckIsoModel(const GearParams& gear);
// a stiffness table's rows: a periodic table over 2 pi of mesh phase, every stiffness positive
std::optional<TableProblem> CheckStiffnessTable(const std::vector<CurvePoint>& table);

}  // namespace gearilc
