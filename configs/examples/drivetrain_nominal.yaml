# The paper's nominal pair (configs/nominal.yaml) spelled as a drivetrain: two bodies, one
# mesh, the drive at the pinion, the paper's load along the mesh's line of action. It gives
# the same metrics as nominal.yaml (tests/experiments/drivetrain_test.cpp, within 1e-7):
# the paper's hybrid coordinates are this drivetrain's rigid mode and mesh deflection.
# Every other section (task, sampling, windows, numerics, learning, ...) is nominal.yaml's.

drivetrain:
  bodies:
    - {name: pinion, inertia_kg_m2: 0.0280625}
    - {name: wheel, inertia_kg_m2: 0.11225}
  meshes:
    - name: stage1
      pinion: pinion
      gear: wheel
      geometry: {module_mm: 3.0, teeth_pinion: 25, teeth_gear: 50, pressure_angle_deg: 20.0}
      stiffness:
        mean_N_per_m: 2.5e8
        min_ratio: 0.5
        harmonics:
          - {order: 1, amplitude_ratio: 0.0584, phase_rad: 0.2833}
          - {order: 2, amplitude_ratio: 0.0599, phase_rad: -0.025}
      transmission_error: {amplitude_um: 20.0}
      contact: {law: unilateral, half_backlash_um: 150.0, damping_N_s_per_m: 4783.0}
  drive: {body: pinion}
  loads:
    - {mesh: stage1, force_N: 2500.0, speed_linear_N_s_per_rad: 2.040, speed_quadratic_N_s2_per_rad2: 0.04472}

task:
  high_speed_rpm: 1000.0
  low_speed_rpm: 200.0
  accel_end_s: 0.5
  brake_end_s: 0.8
  horizon_s: 2.0

sampling:
  rate_Hz: 10000.0

windows:
  mid_start_s: 0.40
  mid_end_s: 0.60
  steady_start_s: 1.0

numerics:
  integrator: cvode
  method: adams
  rtol: 1.0e-8
  atol_x_um: 1.0e-6
  atol_v_m_per_s: 1.0e-8
  atol_theta_rad: 1.0e-10
  atol_omega_rad_per_s: 1.0e-10
  max_step_s: 1.0e-4
  rk4_step_s: 1.0e-6

learning:
  trials: 10
  q_f: 0.98
  gamma0: 0.012
  gamma_up: 1.25
  gamma_max: 0.2
  gamma_down: 0.5
  window_start_s: 0.30
  window_end_s: 1.95
  window_ramp_s: 0.05
  cutoff_Hz: 650.0
  u_min_kN: -0.70
  u_max_kN: 0.70
  du_max_kN: 0.20
  accept_loss_pp: 0.25
  accept_reengagements: 3
  accept_peak_ratio: 1.05
  selection_rms_fraction: 0.9
