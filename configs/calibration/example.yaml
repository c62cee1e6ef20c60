# The README's calibration example: two parameters fitted to two of the paper's figures and a
# measured DTE record (measured.csv beside this file, made as its header says). Run:
#   gearsim calibrate configs/nominal.yaml --targets configs/calibration/example.yaml --out out/calibrate
# The targets file's format, the trace target's CSV and every option: docs/calibrate.md.
parameters:                       # any numeric key, with bounds; quote a list field's key
  - {key: contact.damping_N_s_per_m, min: 1000, max: 20000, scale: log}
  - {key: transmission_error.amplitude_um, min: 5, max: 40}
targets:                          # relative residuals by default; weight 1
  - {case: full, metric: dte_ac_rms_um, value: 19.39}
  - {case: no_tvms, metric: mesh_force_ac_rms_kN, value: 1.176, weight: 2}
  - {trace: measured.csv, column: dte_um, loss: rms}   # t_s + the column; relative RMS difference
options: {seed: 1, target_tolerance: 0.01}   # evaluations: the defaults, 30 and 60 per parameter
