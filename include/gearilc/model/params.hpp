#pragma once
// Plain parameter structs for the gear plant, the task, sampling, windows and numerics.
// Every member is in SI units inside the plant (units in the names where they are not
// obvious); the YAML config uses friendlier units (mm, um, deg, rpm) and the key table
// converts once. Each member's range is an entry of the key table (io/keys.hpp);
// the Check() functions here hold only what relates one member to another, and name the
// config key that carries the problem.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/model/disturbance.hpp"
#include "gearilc/model/invalid.hpp"
#include "gearilc/model/periodic_curve.hpp"

namespace gearilc {


// one Fourier term of the phase-domain mesh stiffness (Eq. 6)
struct StiffnessHarmonic {
  int order = 1;                   // n_i, harmonic order in mesh phase
  double amplitude_N_per_m = 0.0;  // A_i
  double phase_rad = 0.0;          // psi_i
};

enum class StiffnessModel { kHarmonics, kTable, kIso6336 };

// one mesh-order term of the transmission error, A sin(order Z_p theta_avg + phase) (Eq. 8)
struct TeHarmonic {
  int order = 1;
  double amplitude_m = 0.0;
  double phase_rad = 0.0;
};

// a long-period term, once per revolution of the pinion or the gear (runout, eccentricity):
// A sin(order theta + phase), theta = theta_avg (pinion) or theta_avg Z_p / Z_g (gear)
enum class TePer { kPinion, kGear };
struct TeLongPeriod {
  TePer per = TePer::kPinion;
  int order = 1;
  double amplitude_m = 0.0;
  double phase_rad = 0.0;
};

// the geometry ISO 6336-1 method B needs beyond the module, teeth and pressure angle
struct IsoGeometry {
  double face_width_m = 20.0e-3;         // b
  double addendum_coeff_pinion = 1.0;    // h_a* (tip radius r + m (h_a* + x))
  double addendum_coeff_gear = 1.0;
  double dedendum_coeff = 1.25;          // basic rack h_fP / m (C_B)
  double profile_shift_pinion = 0.0;     // x_1
  double profile_shift_gear = 0.0;       // x_2
  double youngs_modulus_pinion_Pa = 206.0e9;
  double youngs_modulus_gear_Pa = 206.0e9;
  double poisson_ratio_pinion = 0.3;
  double poisson_ratio_gear = 0.3;
  double rim_factor = 1.0;               // C_R: 1 for solid gears
  double ramp_fraction = 0.05;           // width of each single/double-zone transition, of a period
  double phase_offset_rad = 0.0;         // mesh phase of the start of the double-pair zone
};

// the gear pair, its mesh and its load (Eq. 2-14, Eq. 3)
struct GearParams {
  double module_m = 3.0e-3;                 // m
  int teeth_pinion = 25;                    // Z_p
  int teeth_gear = 50;                      // Z_g
  double pressure_angle_rad = 0.3490658503988659;  // alpha_0 = 20 deg
  double inertia_pinion_kg_m2 = 0.0280625;  // J_p
  double inertia_gear_kg_m2 = 0.11225;      // J_g
  double mesh_stiffness_N_per_m = 2.5e8;    // k_m
  StiffnessModel stiffness_model = StiffnessModel::kHarmonics;
  std::vector<StiffnessHarmonic> harmonics;  // Eq. 6 terms (harmonics model)
  std::string stiffness_table_file;          // table model: the CSV (mesh_phase_rad, k_N_per_m)
  std::vector<CurvePoint> stiffness_table;   // table model: k over one mesh period of phi_k
  Interpolation stiffness_interpolation = Interpolation::kCubic;
  IsoGeometry iso;                           // iso6336 model
  double stiffness_floor_ratio = 0.5;       // k_min / k_m (Eq. 7)
  double te_amplitude_m = 20.0e-6;          // e_a (Eq. 8), the order-1 mesh term
  std::vector<TeHarmonic> te_harmonics;     // further mesh-order terms
  std::vector<TeLongPeriod> te_long_period;  // once-per-revolution terms
  std::string te_table_file;                // the CSV (pinion_angle_rad, te_um)
  std::vector<CurvePoint> te_table;         // TE over one pinion revolution, added to the terms
  Interpolation te_interpolation = Interpolation::kCubic;
  double half_backlash_m = 150.0e-6;        // b_half (Eq. 10)
  double contact_damping_N_s_per_m = 4783.0;   // c_m (Eq. 13)
  double separated_damping_N_s_per_m = 0.0;    // c_sep: no effect by Eq. 14, kept as a parameter
  std::string contact_law = "unilateral";  // a name of ContactLaws() (contact_law.hpp)
  double static_load_N = 2500.0;               // F_static (Eq. 3)
  double speed_linear_N_s_per_rad = 0.0;       // C_v (the paper's pair: 2.040)
  double speed_quadratic_N_s2_per_rad2 = 0.0;  // C_a (the paper's pair: 0.04472)
  std::vector<DisturbanceTerm> disturbance;         // F_dist (Eq. 3)

  std::optional<Invalid> Check() const;
};

// which terms of the model are on; the ablations of Table 2 switch these off
struct ModelTerms {
  bool tvms = true;              // A_i terms of Eq. 6 (off: k_t = k_m)
  bool stiffness_floor = true;   // the k_min clip of Eq. 7
  bool transmission_error = true;  // e(t) of Eq. 8
  bool backlash = true;          // off: b_half = 0 (also in Eq. 16-17)
  bool contact_damping = true;   // off: c_m = 0
  bool speed_resistance = true;  // off: C_v = C_a = 0
  bool operator==(const ModelTerms&) const = default;
};

// one breakpoint of a piecewise-linear speed profile
struct SpeedPoint {
  double t_s = 0.0;
  double speed_rad_per_s = 0.0;
};

// one piece of the mean-speed task: constant acceleration from t_begin_s on
struct TaskSegment {
  double t_begin_s = 0.0;
  double speed0_rad_per_s = 0.0;  // omega_avg at t_begin_s
  double angle0_rad = 0.0;        // theta_avg at t_begin_s
  double accel_rad_per_s2 = 0.0;  // a_cmd on the piece (Eq. 15)
};

enum class SpeedProfile { kThreeStage, kConstant, kTable };

// the prescribed mean-speed task: the paper's three stages (Eq. 15), a constant speed, or a
// piecewise-linear table; every profile becomes pieces of constant acceleration whose
// starts are stop times of the integrator
struct Task {
  SpeedProfile profile = SpeedProfile::kThreeStage;
  double high_speed_rad_per_s = 1000.0 * 2.0 * 3.141592653589793 / 60.0;  // omega_h
  double low_speed_rad_per_s = 200.0 * 2.0 * 3.141592653589793 / 60.0;    // omega_l
  double accel_end_s = 0.5;  // t_1
  double brake_end_s = 0.8;  // t_2
  double speed_rad_per_s = 0.0;       // constant profile
  std::string table_file;             // table profile: the CSV (t_s, speed_rpm) it was read from
  std::vector<SpeedPoint> table;      // table profile: breakpoints, t strictly increasing from 0
  double horizon_s = 2.0;    // trial length
  double settle_s = 0.0;     // constant profile: the windows start this much later (steady state)

  // the pieces of constant acceleration, in time order (three for the paper's task)
  std::vector<TaskSegment> Segments() const;
  // the piece in force at t (the last one starting at or before t)
  static std::size_t SegmentAt(const std::vector<TaskSegment>& segments, double t_s);
  // a_cmd of the three-stage task's stage (Eq. 15)
  double StageAcceleration(int stage) const;
  // closed-form mean speed and angle of the prescribed task (for tests and checks)
  double SpeedAt(double t_s) const;
  double AngleAt(double t_s) const;
  // every speed of the task multiplied by f (the perturbation batch)
  void ScaleSpeeds(double f);

  std::optional<Invalid> Check() const;
  // the table's rows: t from 0, strictly increasing, reaching the horizon, speeds finite
  static std::optional<TableProblem> CheckTable(const std::vector<SpeedPoint>& table, double horizon_s);
};

// the uniform sampling grid on which inputs, traces and metrics live
struct Sampling {
  double rate_Hz = 10000.0;  // fs; conventions: 10 kHz, both ends of [0, T] included
  // samples a trial may hold: 15 signals x 8 bytes x 2e6 = 240 MB per trace
  static constexpr double kMaxSamples = 2000001.0;

  double period_s() const { return 1.0 / rate_Hz; }
  // grid samples with t_a <= t <= t_b, counted the way the metrics index them (a 1e-9 sample
  // tolerance absorbs round-off in k / fs)
  double SamplesBetween(double t_a, double t_b) const {
    return std::floor(t_b * rate_Hz + 1e-9) - std::ceil(t_a * rate_Hz - 1e-9) + 1.0;
  }
  // samples of a trial, both ends of [0, T] included
  double SamplesOf(const Task& task) const { return std::round(task.horizon_s * rate_Hz) + 1.0; }
  std::optional<Invalid> Check(const Task& task) const;
};

// evaluation windows (docs/model.md)
struct Windows {
  double mid_start_s = 0.40;   // mid-transient window, inclusive
  double mid_end_s = 0.60;     // inclusive
  double steady_start_s = 1.0;  // steady window t >= this, to the horizon

  std::optional<Invalid> Check(const Task& task) const;
  // the windows the metrics use: shifted by the task's settle time
  Windows Effective(const Task& task) const {
    Windows w = *this;
    if (task.profile == SpeedProfile::kConstant) {
      w.mid_start_s += task.settle_s;
      w.mid_end_s += task.settle_s;
      w.steady_start_s += task.settle_s;
    }
    return w;
  }
  // and every window holds samples at the grid's rate
  std::optional<Invalid> Check(const Task& task, const Sampling& sampling) const;
};

enum class IntegratorKind { kCvode, kRk4 };
// kAdamsNewton: Adams with Newton iteration on a dense difference-quotient Jacobian, kept for
// many steps: for a drivetrain whose highest modes bound the fixed-point iteration (a
// planetary set's 6-13 kHz), about half the steps and 0.78x the time (docs/planetary.md)
enum class CvodeMethod { kAdams, kBdf, kAdamsNewton };

// how the plant is integrated
struct Numerics {
  IntegratorKind integrator = IntegratorKind::kCvode;  // CVODE is the default; RK4 cross-checks
  CvodeMethod method = CvodeMethod::kAdams;  // non-stiff plant: Adams with fixed-point iteration
  double rtol = 1.0e-8;                 // relative tolerance (see bench/ for the choice)
  double atol_x_m = 1.0e-12;            // absolute tolerance on x_rel (1e-6 um)
  double atol_v_m_per_s = 1.0e-8;       // on v_rel
  double atol_theta_rad = 1.0e-10;      // on theta_avg
  double atol_omega_rad_per_s = 1.0e-10;  // on omega_avg
  // on a shaft's twist and twist rate: at the paper pinion's 35.2 mm base radius 3.5e-12 m
  // (the order of atol_x) and 3.5e-10 m/s (30 times tighter than atol_v)
  double atol_twist_rad = 1.0e-10;
  double atol_twist_rate_rad_per_s = 1.0e-8;
  double max_step_s = 1.0e-4;           // one sample: a step never spans two unseen switches
  bool zoh_split = true;                // CVODE integrates x_rel - x_c (input_response.hpp): no
                                        // restart at each input sample; false: stop and ReInit there
  bool split_follows_stiffness = true;  // the pair's x_c from an oscillator whose stiffness follows
                                        // the task's mesh phase; false: the mean stiffness
  long max_steps = 5000000;             // CVODE step budget for one trial
  double rk4_step_s = 1.0e-6;           // fixed step of the cross-check integrator
  double event_time_tol_s = 1.0e-13;    // bisection tolerance of the RK4 event location
  double chatter_window_s = 1.0e-9;     // chattering guard: this many events ...
  int chatter_max_events = 64;          // ... inside this window end the trial with a report
  long max_events = 1000000;            // total event budget for one trial

  // the same numerics with rtol, every atol, the RK4 step and the event-time tolerance
  // divided by factor, and the step budget multiplied by it (max_step_s, zoh_split and the
  // chattering guard stay as they are)
  Numerics Tightened(double factor) const;
  std::optional<Invalid> Check(const Sampling& sampling) const;
};

// derived quantities, computed once from GearParams (Eq. 2, 16, 17)
struct Derived {
  double base_radius_pinion_m = 0.0;  // r_p
  double base_radius_gear_m = 0.0;    // r_g
  double equivalent_mass_kg = 0.0;    // m_eq
  double natural_frequency_Hz = 0.0;  // sqrt(k_m / m_eq) / (2 pi)
  double damping_ratio = 0.0;         // c_m / (2 sqrt(k_m m_eq))
  double x_bias_m = 0.0;              // Eq. 16-17
  double G_yu_kN_per_um = 0.0;        // Eq. 17
};

// gear params with the switched-off terms applied, so the plant reads plain numbers
GearParams ApplyTerms(const GearParams& gear, const ModelTerms& terms);
// a term is in when both sets keep it (the config's terms and one mesh's)
ModelTerms BothTerms(const ModelTerms& a, const ModelTerms& b);
Derived ComputeDerived(const GearParams& effective_gear);

}  // namespace gearilc
