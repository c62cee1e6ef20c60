# The planetary set of configs/examples/planetary.yaml written out by hand as a drivetrain (what
# drivetrain.planetary_sets expands into, but for the names: planet1 here, ps1.planet1 there): sun, ring and carrier on bearings, five equally
# spaced planets on bearings on the carrier, ten meshes, the ring held by a torsional support.
# The lateral-torsional model of Lin and Parker (1999) in gearsim's coordinates: each planet's
# bearing deflects radially and tangentially on the carrier (drivetrain.bearings[].on), each
# mesh along its own line of action at the planet's angle. Values are assumed (A), of the order
# of Lin and Parker's example system (their masses and inertias over the base radius squared,
# 1e8 N/m bearings, 5e8 N/m meshes, a 1e9 N/m torsional ring support), not their numbers.
# Geometry: module 2 mm, 24 : 21 : 66 teeth, 20 deg pressure angle; pitch radii 24, 21 and 66
# mm, the planets' pins at 45 mm; (Z_s + Z_r) / N = 90 / 5 = 18, so five equally spaced planets
# can be assembled. Each planet's meshes carry Parker and Lin's (2004) mesh phasing
# (phase_cycles), the sun and the ring in phase at planet 1 (and so at every planet).
#   gearsim modes configs/examples/planetary.yaml
#   gearsim run configs/examples/planetary.yaml --trials 0

drivetrain:
  bodies:
    - {name: sun, inertia_kg_m2: 2.51e-4, mass_kg: 0.4}        # I / r_b^2 = 0.49 kg at r_b = 22.55 mm
    - {name: ring, inertia_kg_m2: 1.261e-2, mass_kg: 2.35}     # I / r_b^2 = 3.28 kg at r_b = 62.02 mm
    - {name: carrier, inertia_kg_m2: 1.449e-2, mass_kg: 5.43}  # I / r_c^2 = 7.16 kg at r_c = 45 mm
    - {name: planet1, inertia_kg_m2: 2.375e-4, mass_kg: 0.66}  # I / r_b^2 = 0.61 kg at r_b = 19.73 mm
    - {name: planet2, inertia_kg_m2: 2.375e-4, mass_kg: 0.66}  # I / r_b^2 = 0.61 kg at r_b = 19.73 mm
    - {name: planet3, inertia_kg_m2: 2.375e-4, mass_kg: 0.66}  # I / r_b^2 = 0.61 kg at r_b = 19.73 mm
    - {name: planet4, inertia_kg_m2: 2.375e-4, mass_kg: 0.66}  # I / r_b^2 = 0.61 kg at r_b = 19.73 mm
    - {name: planet5, inertia_kg_m2: 2.375e-4, mass_kg: 0.66}  # I / r_b^2 = 0.61 kg at r_b = 19.73 mm
  shafts:
    # the ring held to the ground: 1e9 N/m at its base radius, 1e9 x 0.06202^2 N m/rad
    - {name: ring_support, from: ring, to: ground, stiffness_N_m_per_rad: 3.846e6, damping_N_m_s_per_rad: 20.0}
  bearings:
    - {body: sun, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: ring, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: carrier, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: planet1, on: carrier, position_deg: 0, radius_mm: 45.0, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: planet2, on: carrier, position_deg: 72, radius_mm: 45.0, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: planet3, on: carrier, position_deg: 144, radius_mm: 45.0, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: planet4, on: carrier, position_deg: 216, radius_mm: 45.0, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
    - {body: planet5, on: carrier, position_deg: 288, radius_mm: 45.0, stiffness_N_per_m: 1.0e8, damping_N_s_per_m: 200.0}
  meshes:
    # planet 1 at 0 deg: the sun mesh's line of action at psi - 20 + 90 deg, the ring's at psi + 20 - 90 deg
    - name: sun_planet1
      pinion: sun
      gear: planet1
      phase_cycles: 0.0      # Z_s psi / 2 pi mod 1 (Parker and Lin 2004)
      line_of_action_deg: 70
      geometry: {module_mm: 2.0, teeth_pinion: 24, teeth_gear: 21, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    - name: ring_planet1
      pinion: planet1
      gear: ring
      phase_cycles: 0.0      # -Z_r psi / 2 pi mod 1
      line_of_action_deg: -70
      geometry: {module_mm: 2.0, teeth_pinion: 21, teeth_gear: 66, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    # planet 2 at 72 deg: the sun mesh's line of action at psi - 20 + 90 deg, the ring's at psi + 20 - 90 deg
    - name: sun_planet2
      pinion: sun
      gear: planet2
      phase_cycles: 0.8      # Z_s psi / 2 pi mod 1 (Parker and Lin 2004)
      line_of_action_deg: 142
      geometry: {module_mm: 2.0, teeth_pinion: 24, teeth_gear: 21, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    - name: ring_planet2
      pinion: planet2
      gear: ring
      phase_cycles: 0.8      # -Z_r psi / 2 pi mod 1
      line_of_action_deg: 2
      geometry: {module_mm: 2.0, teeth_pinion: 21, teeth_gear: 66, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    # planet 3 at 144 deg: the sun mesh's line of action at psi - 20 + 90 deg, the ring's at psi + 20 - 90 deg
    - name: sun_planet3
      pinion: sun
      gear: planet3
      phase_cycles: 0.6      # Z_s psi / 2 pi mod 1 (Parker and Lin 2004)
      line_of_action_deg: 214
      geometry: {module_mm: 2.0, teeth_pinion: 24, teeth_gear: 21, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    - name: ring_planet3
      pinion: planet3
      gear: ring
      phase_cycles: 0.6      # -Z_r psi / 2 pi mod 1
      line_of_action_deg: 74
      geometry: {module_mm: 2.0, teeth_pinion: 21, teeth_gear: 66, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    # planet 4 at 216 deg: the sun mesh's line of action at psi - 20 + 90 deg, the ring's at psi + 20 - 90 deg
    - name: sun_planet4
      pinion: sun
      gear: planet4
      phase_cycles: 0.4      # Z_s psi / 2 pi mod 1 (Parker and Lin 2004)
      line_of_action_deg: 286
      geometry: {module_mm: 2.0, teeth_pinion: 24, teeth_gear: 21, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    - name: ring_planet4
      pinion: planet4
      gear: ring
      phase_cycles: 0.4      # -Z_r psi / 2 pi mod 1
      line_of_action_deg: 146
      geometry: {module_mm: 2.0, teeth_pinion: 21, teeth_gear: 66, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    # planet 5 at 288 deg: the sun mesh's line of action at psi - 20 + 90 deg, the ring's at psi + 20 - 90 deg
    - name: sun_planet5
      pinion: sun
      gear: planet5
      phase_cycles: 0.2      # Z_s psi / 2 pi mod 1 (Parker and Lin 2004)
      line_of_action_deg: 358
      geometry: {module_mm: 2.0, teeth_pinion: 24, teeth_gear: 21, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
    - name: ring_planet5
      pinion: planet5
      gear: ring
      phase_cycles: 0.2      # -Z_r psi / 2 pi mod 1
      line_of_action_deg: 218
      geometry: {module_mm: 2.0, teeth_pinion: 21, teeth_gear: 66, pressure_angle_deg: 20.0}
      stiffness: {mean_N_per_m: 5.0e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}]}
      transmission_error: {amplitude_um: 5.0}
      contact: {half_backlash_um: 50.0, damping_N_s_per_m: 1000.0}
  drive: {body: carrier, kind: body}
  loads:
    - {body: sun, torque_N_m: 100.0}

task:
  high_speed_rpm: 600.0
  low_speed_rpm: 200.0
  accel_end_s: 0.5
  brake_end_s: 0.8
  horizon_s: 2.0
