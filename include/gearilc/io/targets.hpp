#pragma once
// The targets file of gearsim calibrate: which numeric keys to fit within which bounds, and
// the metrics (or measured series) to fit them to.
//
//   parameters:
//     - {key: contact.damping_N_s_per_m, min: 1000, max: 20000, scale: log}
//   targets:
//     - {case: full, metric: dte_ac_rms_um, value: 19.39}
//     - {case: no_tvms, metric: mesh_force_ac_rms_kN, value: 1.176, weight: 2}
//     - {trace: measured.csv, column: dte_um, loss: rms}
//   options: {seed: 1, global_evaluations: 0, local_evaluations: 0, target_tolerance: 0.01}
//
// (docs/calibrate.md is the users' page; 0 evaluations mean the defaults, 30 and 60 per parameter)
//
// The file is read by the config's reader (config/reader.hpp) over a key table of its own:
// every problem is a ConfigError `file:line:col: path: message`, as for a config, with the
// same rules: plain decimal numbers and integers (a quoted '3000' is refused), each key
// once, unknown keys with "did you mean", a choice's words.
// Each value has its range: bounds inside the key's own range, weight and target_tolerance
// > 0, seed >= 0, global_evaluations and local_evaluations in [0, 1e6] (0: the default), a
// metric's value by the metric's nature (an RMS, a peak-to-peak, a count ... is >= 0, a
// percentage in [0, 100]). A relative residual divides by |value| (or the measured series'
// RMS): a value of 0, or a series that is zero throughout, has no scale and is refused
// unless relative: false.

#include <string>
#include <vector>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/calibrate.hpp"

namespace gearilc {

CalibrationSpec LoadCalibrationSpec(const std::string& path);
CalibrationSpec LoadCalibrationSpecFromString(const std::string& text, const std::string& source);

// the start of a fit: each parameter's value in the base config, clamped into its bounds.
// A key the config does not have (a list element that is not there) or a bound the config
// refuses (make({key=bound}) throws: a relation between keys) is a ConfigError at the
// parameter's key or bound in the targets file (path, or text named source, as loaded)
std::vector<double> CalibrationStart(const CalibrationSpec& spec, const Config& base, const ProblemMaker& make,
                                     const std::string& path);
std::vector<double> CalibrationStartFromString(const CalibrationSpec& spec, const Config& base, const ProblemMaker& make,
                                               const std::string& text, const std::string& source);

}  // namespace gearilc
