#pragma once
// trace.h5: one group per trace (the sampled signals in SI units, each with its unit, and
// the located events), extra matrices at the root, and the resolved config as an attribute.

#include <string>
#include <vector>

#include "gearilc/config/config.hpp"
#include "gearilc/integrate/trace.hpp"

namespace gearilc::io {

// a trace to store under a group name
struct NamedTrial {
  std::string group;
  const TrialResult* trial;
};
// an extra 2-D dataset (rows x columns, row-major) with a unit
struct Matrix {
  std::string name, unit;
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;
};

void WriteTraceH5(const std::string& path, const std::vector<NamedTrial>& trials,
                  const std::vector<Matrix>& matrices, const Config& config);

}  // namespace gearilc::io
