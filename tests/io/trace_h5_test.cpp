// trace.h5 read back with the HDF5 library: a group per trace, every signal the trace's
// length with CF units and a long name over the time scale, compressed, the events with an
// enum kind, role links, the inputs over the trial and time scales, and the config.

#include <catch2/catch.hpp>

#include <H5Cpp.h>
#include <hdf5_hl.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/signals.hpp"
#include "gearilc/io/trace_h5.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {
std::string StringAttr(const H5::H5Object& obj, const std::string& name) {
  std::string v;
  H5::Attribute a = obj.openAttribute(name);
  a.read(a.getStrType(), v);
  return v;
}
}  // namespace

TEST_CASE("trace.h5 holds the signals with units, the events and the config", "[io][h5]") {
  TrialResult r;
  Observation o{1e-6, 0.1, 2e-6, 2.5e8, 100.0, 100.0, 2500.0, 5.0, 1, 1};
  for (int k = 0; k < 5; ++k) r.trace.Append(k * 1e-4, 160e-6, 0.0, 0.0, 0.0, o);
  r.events = {{1.5e-4, EventKind::kContactLoss, 0}, {2.5e-4, EventKind::kReengagement, 1}};
  const std::string path = (std::filesystem::temp_directory_path() / "gearsim_trace_test.h5").string();
  io::InputRows in{r.trace.t_s, {0, 3}, {{0, 0, 0, 0, 0}, {0.1, 0.2, 0.3, 0.2, 0.1}}, {}};
  Config cfg = testing::Nominal();
  cfg.output.h5_deflate_level = 1;
  io::WriteTraceH5(path, {{"baseline", &r, "the baseline"}, {"trial_3", &r, "learning trial 3"}},
                   {{"tradeoff", "trial_3"}}, &in, cfg);
  H5::H5File f(path, H5F_ACC_RDONLY);
  H5::DataSet x = f.openDataSet("/baseline/x_rel");
  hsize_t dims[2] = {0, 0};
  x.getSpace().getSimpleExtentDims(dims);
  CHECK(dims[0] == 5);
  CHECK(StringAttr(x, "units") == "m");
  CHECK(!StringAttr(x, "long_name").empty());
  CHECK(StringAttr(f.openDataSet("/baseline/v_rel"), "units") == "m s-1");
  CHECK(StringAttr(f.openDataSet("/baseline/k_t"), "units") == "N m-1");
  // dte_um is x_rel in micrometres
  double dte[5];
  f.openDataSet("/baseline/dte_um").read(dte, H5::PredType::NATIVE_DOUBLE);
  CHECK(dte[0] == Approx(160.0));
  // t is a dimension scale, attached to the signals; the data are shuffled and deflated
  H5::DataSet t = f.openDataSet("/baseline/t");
  CHECK(H5DSis_scale(t.getId()) > 0);
  CHECK(H5DSis_attached(x.getId(), t.getId(), 0) > 0);
  const H5::DSetCreatPropList p = x.getCreatePlist();
  CHECK(p.getLayout() == H5D_CHUNKED);
  bool deflate = false, shuffle = false;
  for (int i = 0; i < p.getNfilters(); ++i) {
    unsigned flags = 0;
    size_t nelem = 0;
    unsigned cd[4];
    char name[64];
    unsigned config = 0;
    const H5Z_filter_t id = p.getFilter(i, flags, nelem, cd, sizeof name, name, config);
    deflate = deflate || id == H5Z_FILTER_DEFLATE;
    shuffle = shuffle || id == H5Z_FILTER_SHUFFLE;
  }
  CHECK(deflate);
  CHECK(shuffle);
  // events: an enum kind with the names
  H5::DataSet ek = f.openDataSet("/baseline/events/kind");
  CHECK(ek.getTypeClass() == H5T_ENUM);
  H5::EnumType et = ek.getEnumType();
  int codes[2];
  ek.read(codes, et);
  CHECK(et.nameOf(&codes[0], 64) == EventKindName(EventKind::kContactLoss));
  CHECK(et.nameOf(&codes[1], 64) == EventKindName(EventKind::kReengagement));
  // a role is a link to a trial's group
  CHECK(f.nameExists("/tradeoff/x_rel"));
  CHECK(StringAttr(f.openGroup("/trial_3"), "description") == "learning trial 3");
  // the inputs: [trial, t] over the trial and time scales
  H5::DataSet u = f.openDataSet("/u_exec");
  u.getSpace().getSimpleExtentDims(dims);
  CHECK(dims[0] == 2);
  CHECK(dims[1] == 5);
  CHECK(StringAttr(u, "units") == "kN");
  CHECK(H5DSis_attached(u.getId(), f.openDataSet("/trial").getId(), 0) > 0);
  CHECK(H5DSis_attached(u.getId(), f.openDataSet("/t").getId(), 1) > 0);
  int trials[2];
  f.openDataSet("/trial").read(trials, H5::PredType::NATIVE_INT);
  CHECK(trials[1] == 3);
  CHECK(f.openGroup("/").attrExists("config"));
  f.close();
  std::filesystem::remove(path);
}

TEST_CASE("an HDF5 write failure is an error naming the path, not an abort", "[io][h5]") {
  TrialResult r;
  Observation o{};
  for (int k = 0; k < 50000; ++k) r.trace.Append(k * 1e-4, 0.0, 0.0, 0.0, 0.0, o);
  // /dev/full takes the open and refuses every write with ENOSPC: a full disk
  try {
    io::WriteTraceH5("/dev/full", {{"baseline", &r, ""}}, {}, nullptr, testing::Nominal());
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("cannot write /dev/full") == 0);
  }
}

TEST_CASE("trace.h5's own chunk filter reads back through HDF5's: edge chunks, incompressible data", "[io][h5]") {
  // 70000 samples: a whole 65536-value chunk and a padded edge chunk; x_rel is noise that
  // deflate cannot shrink (stored shuffled only), the rest smooth
  TrialResult r;
  std::uint64_t s = 88172645463325252ull;
  std::vector<double> noise;
  for (int k = 0; k < 70000; ++k) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;  // xorshift64
    double bits;
    const std::uint64_t m = (s >> 12) | 0x3ff0000000000000ull;  // a double in [1, 2) of random mantissa
    std::memcpy(&bits, &m, sizeof bits);
    noise.push_back(bits);
    Observation o{1e-6 * k, 0.1, 2e-6, 2.5e8, 100.0 + k, 100.0, 2500.0, 5.0, 1, 1};
    r.trace.Append(k * 1e-4, bits, 0.0, 1e-3 * k, 5.0, o);
  }
  io::InputRows in{r.trace.t_s, {0, 1}, {std::vector<double>(70000, 0.0), noise}, {}};
  const auto dir = std::filesystem::temp_directory_path();
  const std::string packed = (dir / "gearsim_chunks_1.h5").string(), plain = (dir / "gearsim_chunks_0.h5").string();
  Config cfg = testing::Nominal();
  cfg.output.h5_deflate_level = 1;
  io::WriteTraceH5(packed, {{"baseline", &r, ""}}, {}, &in, cfg);
  cfg.output.h5_deflate_level = 0;
  io::WriteTraceH5(plain, {{"baseline", &r, ""}}, {}, &in, cfg);
  H5::H5File a(packed, H5F_ACC_RDONLY), b(plain, H5F_ACC_RDONLY);
  for (const char* name : {"/baseline/x_rel", "/baseline/theta_avg", "/baseline/F_n", "/baseline/t", "/u_exec"}) {
    INFO(name);
    H5::DataSet da = a.openDataSet(name), db = b.openDataSet(name);
    CHECK(da.getCreatePlist().getLayout() == H5D_CHUNKED);
    const hssize_t n = da.getSpace().getSimpleExtentNpoints();
    REQUIRE(n == db.getSpace().getSimpleExtentNpoints());
    std::vector<double> va(static_cast<std::size_t>(n)), vb(static_cast<std::size_t>(n));
    da.read(va.data(), H5::PredType::NATIVE_DOUBLE);
    db.read(vb.data(), H5::PredType::NATIVE_DOUBLE);
    CHECK(va == vb);
  }
  std::vector<double> x(70000);
  a.openDataSet("/baseline/x_rel").read(x.data(), H5::PredType::NATIVE_DOUBLE);
  CHECK(x == noise);
  std::vector<int> flags(70000);
  a.openDataSet("/baseline/I_c").read(flags.data(), H5::PredType::NATIVE_INT);
  CHECK(flags.back() == 1);
  // and it is smaller: the smooth signals deflate
  CHECK(std::filesystem::file_size(packed) < std::filesystem::file_size(plain) * 3 / 4);
  a.close();
  b.close();
  std::filesystem::remove(packed);
  std::filesystem::remove(plain);
}

TEST_CASE("a record made as its group is written is the record itself (NamedTrial::restore)", "[io][h5]") {
  TrialResult r;
  for (int k = 0; k < 300; ++k) {
    Observation o{1e-6 * k, 0.1, 2e-6, 2.5e8, 100.0 + k, 100.0, 2500.0, 5.0, 1, 1};
    r.trace.Append(k * 1e-4, 1e-6 * std::sin(0.1 * k), 0.0, 1e-3 * k, 5.0, o);
  }
  r.events = {{1.5e-4, EventKind::kContactLoss, 0}};
  const auto dir = std::filesystem::temp_directory_path();
  const std::string direct = (dir / "gearsim_direct.h5").string(), made = (dir / "gearsim_made.h5").string();
  const Config cfg = testing::Nominal();
  int calls = 0;
  io::WriteTraceH5(direct, {{"trial_3", &r, "kept"}}, {}, nullptr, cfg);
  io::WriteTraceH5(made, {{"trial_3", nullptr, "kept", [&] { ++calls; return r; }}}, {}, nullptr, cfg);
  CHECK(calls == 1);
  H5::H5File a(direct, H5F_ACC_RDONLY), b(made, H5F_ACC_RDONLY);
  for (const char* name : {"/trial_3/x_rel", "/trial_3/theta_avg", "/trial_3/events/time"}) {
    INFO(name);
    H5::DataSet da = a.openDataSet(name), db = b.openDataSet(name);
    const auto n = static_cast<std::size_t>(da.getSpace().getSimpleExtentNpoints());
    std::vector<double> va(n), vb(static_cast<std::size_t>(db.getSpace().getSimpleExtentNpoints()));
    da.read(va.data(), H5::PredType::NATIVE_DOUBLE);
    db.read(vb.data(), H5::PredType::NATIVE_DOUBLE);
    CHECK(va == vb);
  }
  a.close();
  b.close();
  std::filesystem::remove(direct);
  std::filesystem::remove(made);
}

namespace {
// the datasets (not groups) directly under a group
std::set<std::string> Datasets(const H5::Group& g) {
  std::set<std::string> names;
  for (hsize_t i = 0; i < g.getNumObjs(); ++i)
    if (g.getObjTypeByIdx(i) == H5G_DATASET) names.insert(g.getObjnameByIdx(i));
  return names;
}

// every table entry present in owner is a dataset of g with its unit and its values, and g
// holds no other signal
template <class Owner>
void CheckGroup(const H5::Group& g, const Owner& owner, const std::vector<Signal<Owner>>& table, std::size_t n) {
  std::set<std::string> expected;
  for (const auto& s : table) {
    if (!s.Present(owner)) continue;
    expected.insert(s.name);
    H5::DataSet ds = g.openDataSet(s.name);
    CHECK(StringAttr(ds, "units") == s.unit);
    CHECK(StringAttr(ds, "long_name") == s.long_name);
    std::vector<double> v(n);
    ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
    CHECK(v == s.Values(owner, n));
  }
  CHECK(Datasets(g) == expected);
}
}  // namespace

TEST_CASE("a drivetrain's trace.h5 has every signal of the table, per mesh, body and shaft", "[io][h5]") {
  const Config cfg = testing::SmallDrivetrain();
  const TrialOutcome o = RunTrial(cfg, "t", false);
  const Trace& t = o.result.trace;
  const std::string path = (std::filesystem::temp_directory_path() / "gearsim_trace_dt_test.h5").string();
  io::WriteTraceH5(path, {{"baseline", &o.result, "the baseline"}}, {}, nullptr, cfg);
  H5::H5File f(path, H5F_ACC_RDONLY);
  CheckGroup(f.openGroup("/baseline"), t, TraceSignals(), t.size());
  REQUIRE(t.meshes.size() == 2);
  for (const auto& m : t.meshes) CheckGroup(f.openGroup("/baseline/meshes/" + m.name), m, MeshSignals(), t.size());
  for (const auto& b : t.bodies) CheckGroup(f.openGroup("/baseline/bodies/" + b.name), b, BodySignals(), t.size());
  for (const auto& s : t.shafts) CheckGroup(f.openGroup("/baseline/shafts/" + s.name), s, ShaftSignals(), t.size());
  CHECK(f.nameExists("/baseline/bodies/p1/x"));
  CHECK(!f.nameExists("/baseline/bodies/motor/x"));
  f.close();
  std::filesystem::remove(path);
}
