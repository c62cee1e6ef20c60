#pragma once
// The contact law of the mesh as a type (Eq. 11-14). The plant asks a law three things:
// whether the gap surfaces x_gap = +-b_half bound a dead zone it must track, whether a
// tensile trial force is clipped (so the trial-force surface is watched in contact), and
// the mesh force in a fixed mode, computed without any sign test on the state. A new law
// is one class here and one entry of ContactLaws(); the config key contact.law lists the
// names of that registry.

#include <memory>
#include <string>
#include <vector>

namespace gearilc {

class ContactLaw {
 public:
  virtual ~ContactLaw() = default;
  virtual const char* name() const = 0;
  // the gap surfaces bound a dead zone for this half-backlash
  virtual bool HasDeadZone(double b_half_m) const = 0;
  // a tensile trial force in contact is clipped to zero
  virtual bool Clips() const = 0;
  // signed mesh force F_mesh on flank s (+1 or -1) in a fixed clip state; *trial is the
  // witness of the clip (the trial force k_t delta + c delta_dot), 0 for laws that do not clip
  virtual double Force(double s, bool clipped, double x_gap_m, double x_gap_rate_m_per_s, double k_t_N_per_m,
                       double b_half_m, double c_N_s_per_m, double* trial_N) const = 0;
};

// Eq. 14: compressive only; delta = s x_gap - b_half, delta_dot = s x_gap_dot
class UnilateralContact : public ContactLaw {
 public:
  const char* name() const override { return "unilateral"; }
  bool HasDeadZone(double) const override { return true; }
  bool Clips() const override { return true; }
  double Force(double s, bool clipped, double x_gap, double x_gap_rate, double k_t, double b, double c,
               double* trial) const override {
    *trial = k_t * (s * x_gap - b) + c * s * x_gap_rate;
    return clipped ? 0.0 : s * *trial;
  }
};

// two-sided linear spring-damper that never releases (the "no contact nonlinearity"
// ablation of Table 2): k_t f_b + c x_gap_dot, f_b taken on the mode's flank; without
// backlash one smooth law with no dead zone
class LinearContact : public ContactLaw {
 public:
  const char* name() const override { return "linear"; }
  bool HasDeadZone(double b_half) const override { return b_half != 0.0; }
  bool Clips() const override { return false; }
  double Force(double s, bool, double x_gap, double x_gap_rate, double k_t, double b, double c,
               double* trial) const override {
    *trial = 0.0;
    return k_t * (x_gap - s * b) + c * x_gap_rate;
  }
};

// the registry: name and factory of every law, in the order contact.law lists them
struct ContactLawEntry {
  const char* name;
  std::unique_ptr<ContactLaw> (*make)();
};
const std::vector<ContactLawEntry>& ContactLaws();
std::vector<std::string> ContactLawNames();
// the law of that name; throws std::invalid_argument for an unknown one
std::unique_ptr<ContactLaw> MakeContactLaw(const std::string& name);

}  // namespace gearilc
