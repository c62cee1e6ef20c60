# The nonlinear frequency response of the backlash oscillator: sweep task.speed_rpm with
# continuation, up and down, and see the jumps and the hysteresis band around resonance:
#   gearsim sweep configs/examples/frequency_response.yaml \
#       --param task.speed_rpm=600:2200:201 --continuation both --out out/frf
#   python3 scripts/plot.py out/frf --out out/frf/figures      (Figure 15)
# A constant speed per point, 0.1 s to settle, then a 0.2 s window; no TVMS and no speed
# resistance, so the only excitation is the TE at the mesh frequency. 3 um of TE against
# 10 um of preload deflection keeps the mesh in contact away from resonance; 1500 N s/m is
# a third of the nominal damping, so the resonance is sharp.

gear:
  module_mm: 3.0
  teeth_pinion: 25
  teeth_gear: 50
  pressure_angle_deg: 20.0
  inertia_pinion_kg_m2: 0.0280625
  inertia_gear_kg_m2: 0.11225

stiffness:
  mean_N_per_m: 2.5e8

transmission_error:
  amplitude_um: 3.0

contact:
  half_backlash_um: 150.0
  damping_N_s_per_m: 1500.0

load:
  static_N: 2500.0
  speed_linear_N_s_per_rad: 0.0
  speed_quadratic_N_s2_per_rad2: 0.0

task:
  profile: constant
  speed_rpm: 1000.0                   # swept by --param task.speed_rpm=...
  settle_s: 0.1
  horizon_s: 0.3

# no windows: a constant task's metric windows default to the steady state, settle_s to the
# horizon (0.1-0.3 s)

learning:                             # the learning window must lie in the short horizon
  window_start_s: 0.1
  window_end_s: 0.3
  window_ramp_s: 0.02
