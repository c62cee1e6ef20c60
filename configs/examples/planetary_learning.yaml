# Learning on the planetary set of configs/examples/planetary.yaml (the same set, task and
# loads): five line-of-action actuators, one on each sun-planet mesh, each learning from its
# own mesh (learning.channels), coordinated jointly; and a torque actuator on the sun, the
# practical case (docs/planetary.md compares them). The learner sees each mesh's deflection
# net of its TE (measurement.dte: deflection): these meshes comply with their TE, and learning
# from the DTE, mostly the TE itself, raises the force after two trials (docs/planetary.md).
#   gearsim run configs/examples/planetary_learning.yaml
#   gearsim run configs/examples/planetary_learning.yaml --set learning.coordination=parallel
drivetrain:
  bodies:
    - {name: sun, inertia_kg_m2: 2.51e-4, mass_kg: 0.4}        # I / r_b^2 = 0.49 kg at r_b = 22.55 mm
    - {name: ring, inertia_kg_m2: 1.261e-2, mass_kg: 2.35}     # I / r_b^2 = 3.28 kg at r_b = 62.02 mm
    - {name: carrier, inertia_kg_m2: 1.449e-2, mass_kg: 5.43}  # I / r_c^2 = 7.16 kg at r_c = 45 mm
  shafts:
    # the ring held to the ground: 1e9 N/m at its base radius, 1e9 x 0.06202^2 N m/rad
    - {name: ring_support, from: ring, to: ground, stiffness_N_m_per_rad: 3.846e6, damping_N_m_s_per_rad: 20.0}
  bearings:
    - {body: sun, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: ring, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: carrier, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
  planetary_sets:
    - name: ps1
      sun: sun
      ring: ring
      carrier: carrier
      planets:
        count: 5
        teeth: 21
        inertia_kg_m2: 2.375e-4     # I / r_b^2 = 0.61 kg at r_b = 19.73 mm
        mass_kg: 0.66
        bearing_stiffness_N_per_m: 1.0e8
        bearing_damping_N_s_per_m: 200.0
        angles_deg: null            # equally spaced: 0, 72, 144, 216, 288
        position_error_um: null     # a perfect carrier
      geometry: {module_mm: 2.0, teeth_sun: 24, teeth_ring: 66, pressure_angle_deg: 20.0}
      sun_planet:
        stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
        transmission_error: {amplitude_um: 5.0}
        contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
      ring_planet:
        stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
        transmission_error: {amplitude_um: 5.0}
        contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
      phasing: auto                 # Parker and Lin (2004): Z_s psi / 2 pi and -Z_r psi / 2 pi
  drive: {body: carrier, kind: body}
  loads:
    - {body: sun, torque_N_m: 100.0}

task:
  high_speed_rpm: 600.0
  low_speed_rpm: 200.0
  accel_end_s: 0.5
  brake_end_s: 0.8
  horizon_s: 2.0

actuators:
  - {name: f1, kind: line_of_action, mesh: ps1.sun_planet1}
  - {name: f2, kind: line_of_action, mesh: ps1.sun_planet2}
  - {name: f3, kind: line_of_action, mesh: ps1.sun_planet3}
  - {name: f4, kind: line_of_action, mesh: ps1.sun_planet4}
  - {name: f5, kind: line_of_action, mesh: ps1.sun_planet5}
  - {name: sun_torque, kind: torque, body: sun}

learning:
  trials: 10
  mesh: ps1.sun_planet1
  channels:
    - {actuator: f1, feedback_mesh: ps1.sun_planet1}
    - {actuator: f2, feedback_mesh: ps1.sun_planet2}
    - {actuator: f3, feedback_mesh: ps1.sun_planet3}
    - {actuator: f4, feedback_mesh: ps1.sun_planet4}
    - {actuator: f5, feedback_mesh: ps1.sun_planet5}
  coordination: joint
  # the gains at the mesh frequency at the high speed, 66 teeth x 600 rpm / 60: the static
  # ones misjudge the response 60 Hz below the 721 Hz translational pair
  gain_frequency_Hz: 660.0

measurement:
  dte: deflection
