#pragma once
// The files of a sensitivity output folder, beside a sweep's journal (items/): samples.csv
// (the design's rows in SALib's order, a column per key by its path and per output),
// indices.csv (per output and factor: S1, S1_conf, ST, ST_conf and, with second order, S2
// against every other factor; mu, mu_star, mu_star_conf, sigma for Morris), summary.json.

#include <string>
#include <vector>

#include "gearilc/experiments/sensitivity.hpp"
#include "gearilc/experiments/sweep.hpp"
#include "gearilc/io/summary_json.hpp"

namespace gearilc::io {

// samples.csv: sweep.csv's columns with the first named "sample"
std::string SamplesCsv(const SweepSpec& spec, const std::vector<SweepPoint>& points);
// indices.csv: the defined outputs only (summary.json says why the others are not)
std::string IndicesCsv(const SensitivityDesign& design, const std::vector<OutputIndices>& indices);
// summary.json's "sensitivity": the design and every output's indices (or why it has none)
Json SensitivityJson(const SensitivityDesign& design, const std::vector<OutputIndices>& indices);

}  // namespace gearilc::io
