#pragma once
// trace.h5, written for the tools people open it with (h5py, xarray/h5netcdf, HDFView):
//   - one group per trace: every sampled signal in SI units plus dte_um, each 1-D over the
//     group's time axis `t`, which is an HDF5 dimension scale (xarray: the coordinate);
//     CF-style `units` (UDUNITS grammar: "m s-1", "N m-1", "1") and a `long_name` on every
//     dataset; shuffle + deflate on every dataset (output.h5_deflate_level, default 1; 0:
//     none), its chunks filtered by gearsim (libdeflate, in parallel) into the zlib streams
//     HDF5's own deflate filter reads;
//   - `events` in each group: time, kind (an HDF5 enum of the event names) and the flank
//     after the event;
//   - soft links naming trials by role (tradeoff -> trial_5, ...);
//   - at the root, for a learning run: u_exec[trial, t] in kN over the dimension scales
//     `trial` (the trial index) and `t`;
//   - the resolved config, its hash and the gearsim version as root attributes.

#include <functional>
#include <string>
#include <vector>

#include "gearilc/io/config.hpp"
#include "gearilc/integrate/trace.hpp"

namespace gearilc::io {

// a trace to store under a group name, with one line saying what it is
struct NamedTrial {
  std::string group;
  const TrialResult* trial;  // nullptr: made by restore, written, then freed
  std::string description;
  // a record that is not in memory (a learning run's memory rule): made when its group is
  // written, so a file of many such records never holds more than one of them
  std::function<TrialResult()> restore = {};
};
// another name for a group (an HDF5 soft link): e.g. tradeoff -> trial_5
struct GroupLink {
  std::string name, target;
};
// the executed inputs of a learning run, one row per trial, on the grid t_s
struct InputRows {
  std::vector<double> t_s;
  std::vector<int> trials;                 // the trial index of each row
  std::vector<std::vector<double>> u_kN;   // [row][sample]
  // several channels: the group u_exec with one dataset per actuator, u_exec/<actuator>
  // ([row][sample] in its unit), instead of the dataset u_exec
  struct Channel {
    std::string actuator, unit, feedback_mesh;
    std::vector<std::vector<double>> rows;
  };
  std::vector<Channel> channels;
};

void WriteTraceH5(const std::string& path, const std::vector<NamedTrial>& trials,
                  const std::vector<GroupLink>& links, const InputRows* inputs, const Config& config);

// true after a write failed (a full disk): HDF5 then holds a file it can neither flush nor
// close, and its library end at process exit crashes on it (Debian 12's 1.10.8). A program
// that saw the failure ends with std::_Exit after its own cleanup (gearsim's main does)
bool HDF5FileLeftOpen();

}  // namespace gearilc::io
