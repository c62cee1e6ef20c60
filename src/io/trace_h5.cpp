#include <H5Cpp.h>

#include "gearilc/io/trace_h5.hpp"
#include "gearilc/version.hpp"

#include <stdexcept>

namespace gearilc::io {

namespace {

void StringAttribute(H5::H5Object& obj, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute a = obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  a.write(type, value);
}

void DoubleSet(H5::Group& g, const std::string& name, const std::vector<double>& v,
               const std::string& unit) {
  hsize_t dims[1] = {v.size()};
  H5::DataSpace space(1, dims);
  H5::DataSet ds = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space);
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
  StringAttribute(ds, "unit", unit);
}

void IntSet(H5::Group& g, const std::string& name, const std::vector<int>& v, const std::string& unit) {
  hsize_t dims[1] = {v.size()};
  H5::DataSpace space(1, dims);
  H5::DataSet ds = g.createDataSet(name, H5::PredType::NATIVE_INT, space);
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_INT);
  StringAttribute(ds, "unit", unit);
}

}  // namespace

void WriteTraceH5Unchecked(const std::string& path, const std::vector<NamedTrial>& trials,
                           const std::vector<Matrix>& matrices, const Config& config);

void WriteTraceH5(const std::string& path, const std::vector<NamedTrial>& trials,
                  const std::vector<Matrix>& matrices, const Config& config) {
  // H5::Exception is not a std::exception: say what failed, with the path, as every io error
  try {
    WriteTraceH5Unchecked(path, trials, matrices, config);
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot write " + path + ": HDF5 " + e.getFuncName() + ": " + e.getDetailMsg());
  }
}

void WriteTraceH5Unchecked(const std::string& path, const std::vector<NamedTrial>& trials,
                           const std::vector<Matrix>& matrices, const Config& config) {
  H5::Exception::dontPrint();
  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group root = file.openGroup("/");
  StringAttribute(root, "config", ToYaml(config));
  StringAttribute(root, "config_hash", ConfigHash(config));
  StringAttribute(root, "gearsim_version", kVersion);
  for (const auto& nt : trials) {
    H5::Group g = file.createGroup("/" + nt.group);
    const Trace& tr = nt.trial->trace;
    DoubleSet(g, "t", tr.t_s, "s");
    DoubleSet(g, "x_rel", tr.x_rel_m, "m");
    DoubleSet(g, "v_rel", tr.v_rel_m_per_s, "m/s");
    DoubleSet(g, "theta_avg", tr.theta_avg_rad, "rad");
    DoubleSet(g, "omega_avg", tr.omega_avg_rad_per_s, "rad/s");
    DoubleSet(g, "x_gap", tr.x_gap_m, "m");
    DoubleSet(g, "e", tr.e_m, "m");
    DoubleSet(g, "k_t", tr.k_t_N_per_m, "N/m");
    DoubleSet(g, "F_n", tr.F_n_N, "N");
    DoubleSet(g, "F_mesh", tr.F_mesh_N, "N");
    DoubleSet(g, "F_load", tr.F_load_N, "N");
    DoubleSet(g, "F_c", tr.F_c_N, "N");
    DoubleSet(g, "a_ctrl", tr.a_ctrl_rad_per_s2, "rad/s^2");
    IntSet(g, "I_c", tr.I_c, "1");
    IntSet(g, "s_c", tr.s_c, "1");
    // the located events: time, kind code, flank after the event
    H5::Group ev = g.createGroup("events");
    std::vector<double> t;
    std::vector<int> kind, flank;
    for (const auto& e : nt.trial->events) {
      t.push_back(e.t_s);
      kind.push_back(static_cast<int>(e.kind));
      flank.push_back(e.flank);
    }
    DoubleSet(ev, "time", t, "s");
    IntSet(ev, "kind", kind, "1");
    IntSet(ev, "flank", flank, "1");
    std::string names;
    for (int k = 0; k < kNumEventKinds; ++k) {
      if (k) names += ',';
      names += EventKindName(static_cast<EventKind>(k));
    }
    StringAttribute(ev, "kind_names", names);
  }
  for (const auto& m : matrices) {
    hsize_t dims[2] = {m.rows, m.cols};
    H5::DataSpace space(2, dims);
    H5::DataSet ds = root.createDataSet(m.name, H5::PredType::NATIVE_DOUBLE, space);
    if (!m.data.empty()) ds.write(m.data.data(), H5::PredType::NATIVE_DOUBLE);
    StringAttribute(ds, "unit", m.unit);
  }
  file.close();
}

}  // namespace gearilc::io
