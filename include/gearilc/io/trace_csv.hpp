#pragma once
// CSV traces: one row per grid sample with SI units in the header, the located events,
// and the executed inputs of every trial.

#include <string>
#include <vector>

#include "gearilc/integrate/trace.hpp"

namespace gearilc::io {

void WriteTraceCsv(const std::string& path, const TrialResult& trial);
void WriteEventsCsv(const std::string& path, const TrialResult& trial);
// t_s, then u_exec_<j>_<unit> per trial (kN, or N_m for a torque channel); fs sets the time column
std::string InputsCsv(const std::vector<std::vector<double>>& u_exec_kN, double fs, const std::string& unit = "kN");

}  // namespace gearilc::io
