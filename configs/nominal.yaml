# gearsim nominal case: the paper's spur-gear pair and task, as fixed in docs/model.md
# (every key, its reason and source: docs/config.md). Provenance of each value after '#':
#   P = stated in the paper, D = derived from the paper's numbers,
#   C = calibrated so the uncontrolled rows of Table 2 are reproduced, A = assumed.
# Every key is documented in docs/config.md (unit, default, range, meaning).

gear:
  module_mm: 3.0                  # C
  teeth_pinion: 25                # C
  teeth_gear: 50                  # C
  pressure_angle_deg: 20.0        # A: the standard involute pressure angle
  inertia_pinion_kg_m2: 0.0280625  # C (-> r_p 35.24 mm, m_eq 11.30 kg, f_n 748.6 Hz)
  inertia_gear_kg_m2: 0.11225     # C

stiffness:
  mean_N_per_m: 2.5e8             # D: F_static / k_m = 10 um (Sec. 2.1.5)
  min_ratio: 0.5                  # P: k_min = 0.5 k_m (Eq. 7)
  harmonics:                      # C: Eq. 6 terms, amplitude as a fraction of k_m
    - {order: 1, amplitude_ratio: 0.0584, phase_rad: 0.2833}
    - {order: 2, amplitude_ratio: 0.0599, phase_rad: -0.025}

transmission_error:
  amplitude_um: 20.0              # C: e_a (Eq. 8)

contact:
  law: unilateral                 # P: Eq. 14 (linear: the two-sided ablation law)
  half_backlash_um: 150.0         # D: x_rel(0) = 160 um with F_static/k_m = 10 um (Eq. 16)
  damping_N_s_per_m: 4783.0       # C: damping ratio 0.045
  separated_damping_N_s_per_m: 0.0  # A: c_sep has no effect on the force (Eq. 14)

load:
  static_N: 2500.0                # P: F_static = 2.5 kN
  speed_linear_N_s_per_rad: 2.040     # C: C_v
  speed_quadratic_N_s2_per_rad2: 0.04472  # C: C_a

task:                             # P: Eq. 15
  high_speed_rpm: 1000.0
  low_speed_rpm: 200.0
  accel_end_s: 0.5
  brake_end_s: 0.8
  horizon_s: 2.0

sampling:
  rate_Hz: 10000.0                # conventions: 10 kHz (loss percentages are integers over 2001)

windows:                          # P: Sec. 3.1
  mid_start_s: 0.40
  mid_end_s: 0.60
  steady_start_s: 1.0

numerics:
  integrator: cvode               # cvode (default) | rk4 (fixed-step cross-check)
  method: adams                   # A: non-stiff plant (f_n 749 Hz); see bench/ for BDF
  rtol: 1.0e-8                    # A: passes the 0.05 % convergence test (tests/convergence)
  atol_x_um: 1.0e-6
  atol_v_m_per_s: 1.0e-8
  atol_theta_rad: 1.0e-10
  atol_omega_rad_per_s: 1.0e-10
  max_step_s: 1.0e-4              # A: one sample period
  rk4_step_s: 1.0e-6              # conventions: the independent implementation's 1 us step

check:
  tighten_factor: 10.0            # A: --check repeats every trial (run) or case (ablate) with tolerances / 10
  rel_threshold: 0.002            # A: 0.2 % relative change marks a metric unconverged

output:
  format: h5

learning:                         # CF-ILC (Sec. 2.2, Algorithm 1); docs/model.md settings
  trials: 10                      # learning trials after the baseline trial 0
  q_f: 0.98                       # Eq. 19 retention factor
  gamma0: 0.012                   # initial learning gain
  gamma_up: 1.25                  # x after an accepted trial ...
  gamma_max: 0.2                  # ... capped here
  gamma_down: 0.5                 # x after a rollback
  window_start_s: 0.30            # raised-cosine window support 0.30-1.95 s
  window_end_s: 1.95
  window_ramp_s: 0.05             # plateau P = 0.35-1.90 s
  cutoff_Hz: 650.0                # P: Q_lp cutoff
  u_min_kN: -0.70                 # Pi_U
  u_max_kN: 0.70
  du_max_kN: 0.20                 # Pi_V
  accept_loss_pp: 0.25            # acceptance vs the last accepted trial
  accept_reengagements: 3
  accept_peak_ratio: 1.05
  selection_rms_fraction: 0.9     # trade-off: S_RMS >= 0.9 x best
  rollback: true                  # false (or --no-rollback): the matched comparator of Sec. 3.5

measurement:                      # the DTE feedback the learner sees (Eq. 17)
  noise_um: 0.0                   # measurement noise amplitude (uniform +-), off nominally
  noise_seed: 1

perturb:                          # Sec. 3.6 batch; the paper gives no spreads, only that damping,
                                  # load and resistance get wider ones. A = assumed, reasons:
  sigma_stiffness: 0.05           # A: k_m and TVMS amplitudes share it; geometry-derived, well known
  sigma_speed: 0.05               # A: omega_h and omega_l share it; the duty cycle's spread
  sigma_resistance: 0.20          # A: C_v and C_a share it; lumped, weakly identified (wider)
  sigma_backlash: 0.10            # A: a tolerance-class spread of b_half
  sigma_damping: 0.20             # A: c_m, lumped (wider)
  sigma_load: 0.20                # A: F_static, operating load (wider)
  sigma_te: 0.10                  # A: e_a, manufacturing error amplitude
  sigma_inertia_pinion: 0.03      # A: J_p from mass properties
  sigma_inertia_gear: 0.03        # A: J_g
  noise_scale_um: 0.10            # A: DTE-feedback noise amplitude = 0.1 um x |N(0, 1)| (half-normal)
  factor_floor: 0.05              # P: f_p = max(1 + sigma_p xi, 0.05)
  seed: 2026                      # default batch seed (--seed overrides)

compare:                          # Sec. 3.5 speed-channel comparators (gearsim compare)
  accel_bound_rad_per_s2: 20.0    # A: ~10 % of the run-up acceleration (209 rad/s^2)
  # A: gains on e = -DTE (um), output added to a_cmd. Stable and unsaturated on the nominal
  # case (peak |a| 0.66 and 0.51 of the bound). Larger integral gains buy a little more
  # suppression only by bending the speed task (Ki = 50: 8 % force, 16 rad/s off the task).
  pid_kp: 0.2                     # rad/s^2 per um
  pid_ki: 2.0                     # rad/s^3 per um
  pid_kd: 1.0e-4                  # rad/s per um
  ipid_kp: 0.1                    # incremental form, a separate tuning
  ipid_ki: 5.0
  ipid_kd: 0.5e-4
