# One spur pair on bearings: the 6-DOF lateral-torsional model of Kahraman (1994), each gear
# turning and translating in x and y on an isotropic bearing, the line of action along y.
# The pair, its mesh and its load are the paper's nominal ones; the bearings are assumed (A)
# rolling-element bearings of 1e9 N/m (Kahraman's bearing-to-mesh stiffness ratio of about 4).

drivetrain:
  bodies:
    - {name: pinion, inertia_kg_m2: 0.0280625, mass_kg: 5.0}   # A: the paper's pinion, a 5 kg steel blank
    - {name: wheel, inertia_kg_m2: 0.11225, mass_kg: 10.0}     # A: the paper's gear
  bearings:
    - {body: pinion, stiffness_N_per_m: 1.0e9, damping_N_s_per_m: 2000.0}
    - {body: wheel, stiffness_N_per_m: 1.0e9, damping_N_s_per_m: 2000.0}
  meshes:
    - name: mesh
      pinion: pinion
      gear: wheel
      line_of_action_deg: 90.0
      geometry: {module_mm: 3.0, teeth_pinion: 25, teeth_gear: 50, pressure_angle_deg: 20.0}
      stiffness:
        mean_N_per_m: 2.5e8
        harmonics:
          - {order: 1, amplitude_ratio: 0.0584, phase_rad: 0.2833}
          - {order: 2, amplitude_ratio: 0.0599, phase_rad: -0.025}
      transmission_error: {amplitude_um: 20.0}
      contact: {half_backlash_um: 150.0, damping_N_s_per_m: 4783.0}
  drive: {body: pinion}
  loads:
    - {mesh: mesh, force_N: 2500.0, speed_linear_N_s_per_rad: 2.040, speed_quadratic_N_s2_per_rad2: 0.04472}

task:
  high_speed_rpm: 1000.0
  low_speed_rpm: 200.0
  accel_end_s: 0.5
  brake_end_s: 0.8
  horizon_s: 2.0
