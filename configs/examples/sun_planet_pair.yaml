# One sun-planet mesh of configs/examples/planetary.yaml alone, as a pair: the sun and one planet
# on a rigid carrier, the planet's share of the sun's load, the same mesh frequency. Its mesh
# mode is the set's mesh modes' order (f_n 6814 Hz, like the sun-planet mesh "between its two
# bodies alone" that gearsim prints for the set), which the paper's pair (749 Hz) is not: it is
# the yardstick for what ten such meshes in one set cost (bench/speed.py --only drivetrains).
#   gearsim run configs/examples/sun_planet_pair.yaml --trials 0 --out out/sun_planet_pair

gear:
  module_mm: 2.0                  # planetary.yaml's geometry
  teeth_pinion: 24                # the sun
  teeth_gear: 21                  # a planet
  pressure_angle_deg: 20.0
  inertia_pinion_kg_m2: 2.51e-4   # planetary.yaml's sun
  inertia_gear_kg_m2: 2.375e-4    # planetary.yaml's planet

stiffness:
  mean_N_per_m: 5.0e8             # planetary.yaml's sun_planet mesh
  harmonics:
    - {order: 1, amplitude_ratio: 0.05, phase_rad: 0.0}

transmission_error:
  amplitude_um: 5.0

contact:
  half_backlash_um: 50.0
  damping_N_s_per_m: 1000.0

load:
  static_N: 886.8                 # a fifth of the sun's 100 N m at its 22.553 mm base radius
  speed_linear_N_s_per_rad: 0.0   # the set's load is a constant torque
  speed_quadratic_N_s2_per_rad2: 0.0

task:                             # the set's task in the mesh's terms: 660 Hz at the top speed
  high_speed_rpm: 1650.0          # 600 rpm of the carrier against the held ring: 1.1 Hz per rpm, 24 teeth
  low_speed_rpm: 550.0            # 200 rpm of the carrier
  accel_end_s: 0.5
  brake_end_s: 0.8
  horizon_s: 2.0
