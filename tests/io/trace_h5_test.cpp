// trace.h5 read back with the HDF5 library: a group per trace, every signal the trace's
// length with its unit, the events, and the config.

#include <catch2/catch.hpp>

#include <H5Cpp.h>

#include <filesystem>

#include "gearilc/io/trace_h5.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("trace.h5 holds the signals with units, the events and the config", "[io][h5]") {
  TrialResult r;
  Observation o{1e-6, 0.1, 2e-6, 2.5e8, 100.0, 100.0, 2500.0, 5.0, 1, 1};
  for (int k = 0; k < 5; ++k) r.trace.Append(k * 1e-4, {160e-6, 0.0, 0.0, 0.0}, o);
  r.events = {{1.5e-4, EventKind::kContactLoss, 0}};
  const std::string path = (std::filesystem::temp_directory_path() / "gearsim_trace_test.h5").string();
  io::Matrix m{"u_exec", "kN", 2, 3, {1, 2, 3, 4, 5, 6}};
  io::WriteTraceH5(path, {{"baseline", &r}}, {m}, testing::Nominal());
  H5::H5File f(path, H5F_ACC_RDONLY);
  H5::DataSet x = f.openDataSet("/baseline/x_rel");
  hsize_t dims[2] = {0, 0};
  x.getSpace().getSimpleExtentDims(dims);
  CHECK(dims[0] == 5);
  std::string unit;
  H5::Attribute a = x.openAttribute("unit");
  a.read(a.getStrType(), unit);
  CHECK(unit == "m");
  H5::DataSet ev = f.openDataSet("/baseline/events/time");
  ev.getSpace().getSimpleExtentDims(dims);
  CHECK(dims[0] == 1);
  H5::DataSet u = f.openDataSet("/u_exec");
  u.getSpace().getSimpleExtentDims(dims);
  CHECK(dims[0] == 2);
  CHECK(dims[1] == 3);
  CHECK(f.openGroup("/").attrExists("config"));
  f.close();
  std::filesystem::remove(path);
}

TEST_CASE("an HDF5 write failure is an error naming the path, not an abort", "[io][h5]") {
  TrialResult r;
  Observation o{};
  for (int k = 0; k < 50000; ++k) r.trace.Append(k * 1e-4, {0.0, 0.0, 0.0, 0.0}, o);
  // /dev/full takes the open and refuses every write with ENOSPC: a full disk
  try {
    io::WriteTraceH5("/dev/full", {{"baseline", &r}}, {}, testing::Nominal());
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("cannot write /dev/full") == 0);
  }
}
