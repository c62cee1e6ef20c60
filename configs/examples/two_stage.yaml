# A two-stage spur reducer driven by a speed-controlled motor: motor -(s1)- p1 | g1 -(s2)- p2 | g2,
# 25:50 then 20:60 (ratio 6), a load torque on the output gear g2. Both meshes carry the
# paper's mesh model (harmonic TVMS, TE, backlash, unilateral contact); each mesh's events
# are located on its own witnesses. The task is the motor's speed (the paper's profile).
# Values are assumed (A) for a small industrial reducer, chosen so both stages carry about the
# paper's 2.5 kN mesh load and the first torsional modes sit near the paper's 750 Hz.

drivetrain:
  bodies:
    - {name: motor, inertia_kg_m2: 0.05}     # A: a 4 kW servo motor's rotor and coupling
    - {name: p1, inertia_kg_m2: 0.0280625}   # the paper's pinion
    - {name: g1, inertia_kg_m2: 0.11225}     # the paper's gear
    - {name: p2, inertia_kg_m2: 0.03}        # A: 20 teeth, module 4 mm, 40 mm face
    - {name: g2, inertia_kg_m2: 0.6}         # A: 60 teeth with the output flange
  shafts:
    - {name: s1, from: motor, to: p1, stiffness_N_m_per_rad: 2.0e5, damping_N_m_s_per_rad: 2.0}   # A: a 40 mm steel shaft, 0.3 m
    - {name: s2, from: g1, to: p2, stiffness_N_m_per_rad: 5.0e5, damping_N_m_s_per_rad: 5.0}     # A: the intermediate shaft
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
  drive: {body: motor, kind: body}
  loads:
    - {body: g2, torque_N_m: 450.0, speed_linear_N_m_s_per_rad: 0.5}   # A: about 4 kN on stage 2

task:
  high_speed_rpm: 1000.0
  low_speed_rpm: 200.0
  accel_end_s: 0.5
  brake_end_s: 0.8
  horizon_s: 2.0

learning:
  mesh: stage1
