#pragma once
// The one table of a trace's signals: every writer (CSV, HDF5, the Python binding) and the
// calibration targets' trace columns read it, so a signal added here appears everywhere and
// a writer that misses one fails tests/integrate/signals_test.cpp.
//
// A signal has one name and one unit. CSV columns and Python keys carry the unit as a suffix
// (x_rel_m, the CSV has no attributes); HDF5 datasets the bare name with a units attribute
// (x_rel, units "m"). A derived signal is a member scaled, named with its unit in every
// writer (dte_um: x_rel in micrometres).

#include <optional>
#include <string>
#include <vector>

#include "gearilc/integrate/trace.hpp"

namespace gearilc {

// where a signal lives: the flat trace (the controlled mesh and the task) or one entry of a
// drivetrain's meshes, bodies or shafts
enum class SignalScope { kTrace, kMesh, kBody, kShaft };

template <class Owner>
struct Signal {
  const char* name;       // HDF5 dataset: x_rel
  const char* suffix;     // unit suffix of the CSV column and Python key: m ("" for a flag or
                          // a name that carries its unit)
  const char* unit;       // UDUNITS unit of the HDF5 attribute: "m s-1"
  const char* long_name;  // HDF5 long_name
  std::vector<double> Owner::*real = nullptr;  // a real signal, or
  std::vector<int> Owner::*flag = nullptr;     // a 0/±1 flag
  double scale = 1.0;                          // a derived view: real * scale
  // absent when empty (a body without a bearing has no x, y)
  bool optional = false;
  // the flat trace's stand-in where a trace built without the driver lacks it (0: zeros)
  std::vector<double> Owner::*fallback = nullptr;

  // CSV column and Python key: x_rel_m, I_c
  std::string Column() const { return *suffix ? std::string(name) + "_" + suffix : std::string(name); }
  // the values over n samples: the member scaled, its stand-in, or zeros (flags as doubles)
  std::vector<double> Values(const Owner& o, std::size_t n) const;
  // a real signal its writers can take as it stands: unscaled, the trace's length
  bool Plain(const Owner& o, std::size_t n) const { return real && scale == 1.0 && (o.*real).size() == n; }
  // present in o (an optional signal is absent when empty)
  bool Present(const Owner& o) const { return !optional || !(real ? (o.*real).empty() : (o.*flag).empty()); }
};

const std::vector<Signal<Trace>>& TraceSignals();
const std::vector<Signal<MeshTrace>>& MeshSignals();
const std::vector<Signal<BodyTrace>>& BodySignals();
const std::vector<Signal<ShaftTrace>>& ShaftSignals();

// every CSV column of a trace, in the CSV's order: the flat signals, then each mesh's,
// body's and shaft's prefixed by its name (stage1.x_rel_m)
std::vector<std::string> TraceColumns(const Trace& trace);
// a CSV column's values (the flat signals' or "<mesh>.<column>"), nothing if the trace has none
std::optional<std::vector<double>> ColumnValues(const Trace& trace, const std::string& column);
// the columns a calibration trace target can name: every real flat signal but the time, and
// "<mesh>.<column>" of a real mesh signal (its mesh is checked against the trace)
bool IsTargetColumn(const std::string& column);
std::vector<std::string> TargetColumns();

template <class Owner>
std::vector<double> Signal<Owner>::Values(const Owner& o, std::size_t n) const {
  std::vector<double> v;
  v.reserve(n);
  if (flag) {
    for (int i : o.*flag) v.push_back(static_cast<double>(i));
  } else if ((o.*real).size() == n || !fallback) {
    for (double x : o.*real) v.push_back(scale == 1.0 ? x : x * scale);
  } else {
    v = o.*fallback;
  }
  if (v.size() != n && !Present(o)) v.clear();
  else if (v.size() != n) v.assign(n, 0.0);
  return v;
}

}  // namespace gearilc
