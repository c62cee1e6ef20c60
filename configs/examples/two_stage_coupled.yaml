# The strongly coupled variant of two_stage_learning.yaml: a soft intermediate shaft s2 puts a
# torsional mode (165 Hz, s2 84 % of its strain energy) on stage 2's mesh frequency at the
# high speed (167 Hz at 1000 rpm), and the channels are the torques a real reducer has: the
# motor's torque command, learning from stage 1, and an auxiliary torque on the intermediate
# gear g1, learning from stage 2. Each moves both meshes (the gain matrix's off-diagonal
# entries are as large as its diagonal at 167 Hz), which is where parallel channels work
# against each other and a joint update does not (docs/multichannel.md).

drivetrain:
  bodies:
    - {name: ref, inertia_kg_m2: 0.001}     # the speed reference: its angle is the task's (inertia unused)
    - {name: motor, inertia_kg_m2: 0.05}     # A: a 4 kW servo motor's rotor and coupling
    - {name: p1, inertia_kg_m2: 0.0280625}   # the paper's pinion
    - {name: g1, inertia_kg_m2: 0.11225}     # the paper's gear
    - {name: p2, inertia_kg_m2: 0.03}        # A: 20 teeth, module 4 mm, 40 mm face
    - {name: g2, inertia_kg_m2: 0.6}         # A: 60 teeth with the output flange
  shafts:
    # A: a servo PI speed loop with a 100 Hz crossover on the train's inertia at the motor (0.13 kg m2):
    # K_p = J 2 pi 100 = 82 N m s/rad (the damper), K_i = K_p 2 pi 100 / 4 = 12900 N m/rad (the spring)
    - {name: speed_loop, from: ref, to: motor, stiffness_N_m_per_rad: 12900.0, damping_N_m_s_per_rad: 82.0}
    - {name: s1, from: motor, to: p1, stiffness_N_m_per_rad: 2.0e5, damping_N_m_s_per_rad: 2.0}   # A: a 40 mm steel shaft, 0.3 m
    # A: a soft intermediate shaft, 44 mm and 0.3 m of steel (G J / L = 1e5 N m/rad): its mode meets stage 2's mesh frequency
    - {name: s2, from: g1, to: p2, stiffness_N_m_per_rad: 1.0e5, damping_N_m_s_per_rad: 5.0}
  meshes:
    - name: stage1
      pinion: p1
      gear: g1
      geometry: {module_mm: 3.0, teeth_pinion: 25, teeth_gear: 50, pressure_angle_deg: 20.0}
      stiffness:
        mean_N_per_m: 2.5e8
        harmonics:
          - {order: 1, amplitude_ratio: 0.0584, phase_rad: 0.2833}
          - {order: 2, amplitude_ratio: 0.0599, phase_rad: -0.025}
      transmission_error: {amplitude_um: 20.0}
      contact: {half_backlash_um: 150.0, damping_N_s_per_m: 4783.0}
    - name: stage2
      pinion: p2
      gear: g2
      geometry: {module_mm: 4.0, teeth_pinion: 20, teeth_gear: 60, pressure_angle_deg: 20.0}
      stiffness:
        mean_N_per_m: 4.0e8                 # A: a 40 mm face at about 1e10 N/m per m of face
        harmonics:
          - {order: 1, amplitude_ratio: 0.06, phase_rad: 0.5}
      transmission_error: {amplitude_um: 15.0}
      contact: {half_backlash_um: 120.0, damping_N_s_per_m: 8000.0}
  drive: {body: ref, kind: body}
  loads:
    - {body: g2, torque_N_m: 450.0, speed_linear_N_m_s_per_rad: 0.5}   # A: about 4 kN on stage 2

actuators:
  - {name: loa1, kind: line_of_action, mesh: stage1}
  - {name: loa2, kind: line_of_action, mesh: stage2}
  - {name: motor, kind: torque, body: motor}
  - {name: aux2, kind: torque, body: g1}

task:
  high_speed_rpm: 1000.0
  low_speed_rpm: 200.0
  accel_end_s: 0.5
  brake_end_s: 0.8
  horizon_s: 2.0

learning:
  mesh: stage1
  channels:
    - {actuator: motor, feedback_mesh: stage1}
    - {actuator: aux2, feedback_mesh: stage2}
  coordination: joint
  # the torques move the meshes only dynamically (the speed loop holds them statically): the
  # gains are taken at stage 2's mesh frequency at the high speed, 20 teeth x 500 rpm / 60
  gain_frequency_Hz: 167.0
