// The signal table: its names follow one rule (a CSV column is the name with its unit as a
// suffix), none repeats, a derived view is its member scaled, a stand-in fills a signal a
// bare trace lacks, and a column is found in the flat trace or a drivetrain mesh by name.

#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "gearilc/integrate/signals.hpp"

using namespace gearilc;

namespace {
template <class Owner>
void CheckNames(const std::vector<Signal<Owner>>& table) {
  std::set<std::string> names, columns;
  for (const auto& s : table) {
    CHECK(names.insert(s.name).second);
    CHECK(columns.insert(s.Column()).second);
    CHECK((s.real == nullptr) != (s.flag == nullptr));  // a real signal or a flag
    CHECK(std::string(s.unit).size() > 0);
    CHECK(std::string(s.long_name).size() >= 4);  // "time" is the shortest
    // the suffix spells the UDUNITS unit ("m s-1" is m_per_s); a flag and a named view carry none
    if (s.flag) CHECK(std::string(s.suffix).empty());
    if (s.scale != 1.0) CHECK(std::string(s.name).find(s.unit) != std::string::npos);
  }
}
}  // namespace

TEST_CASE("every signal has one name, one column and a unit", "[signals]") {
  CheckNames(TraceSignals());
  CheckNames(MeshSignals());
  CheckNames(BodySignals());
  CheckNames(ShaftSignals());
  CHECK(TraceSignals()[0].Column() == "t_s");
  // the CSV columns of gearsim 1.x keep their places
  const std::vector<std::string> first = {"t_s", "x_rel_m", "v_rel_m_per_s", "theta_avg_rad", "omega_avg_rad_per_s",
                                          "x_gap_m", "e_m", "k_t_N_per_m", "F_n_N", "F_mesh_N", "F_load_N", "F_c_N",
                                          "a_ctrl_rad_per_s2", "I_c", "s_c", "F_cmd_N", "T_pinion_N_m", "T_gear_N_m"};
  Trace bare;
  const auto columns = TraceColumns(bare);
  REQUIRE(columns.size() >= first.size());
  CHECK(std::vector<std::string>(columns.begin(), columns.begin() + static_cast<long>(first.size())) == first);
}

TEST_CASE("a derived view is its member scaled; a stand-in or zeros fill what a bare trace lacks", "[signals]") {
  Trace t;
  Observation o{1e-6, 0.1, 2e-6, 2.5e8, 100.0, -2500.0, 2500.0, 5.0, 1, -1};
  for (int k = 0; k < 3; ++k) t.Append(k * 1e-4, 40e-6 * k, 0.0, 0.0, 0.0, o);
  const auto dte = ColumnValues(t, "dte_um");
  REQUIRE(dte);
  CHECK(*dte == std::vector<double>{0.0, 40e-6 * 1e6, 80e-6 * 1e6});
  CHECK(*ColumnValues(t, "mesh_force_kN") == std::vector<double>(3, -2.5));
  // no commanded force recorded: the applied one; no torques: zeros; flags as numbers
  CHECK(*ColumnValues(t, "F_cmd_N") == t.F_c_N);
  CHECK(*ColumnValues(t, "T_pinion_N_m") == std::vector<double>(3, 0.0));
  CHECK(*ColumnValues(t, "s_c") == std::vector<double>(3, -1.0));
  CHECK(!ColumnValues(t, "nothing_m"));
  CHECK(!ColumnValues(t, "stage2.dte_um"));  // no such mesh
  t.meshes.push_back({});
  t.meshes[0].name = "stage2";
  t.meshes[0].x_rel_m = {1e-6, 2e-6, 3e-6};
  const auto m = ColumnValues(t, "stage2.dte_um");
  REQUIRE(m);
  CHECK((*m)[2] == Approx(3.0));
  CHECK(!ColumnValues(t, "stage2.theta_rad"));  // a body's column, not a mesh's
}

TEST_CASE("a body without a bearing has no translation columns", "[signals]") {
  Trace t;
  t.t_s = {0.0, 1.0};
  t.bodies.resize(2);
  t.bodies[0].name = "a";
  t.bodies[1].name = "b";
  for (auto& b : t.bodies) b.theta_rad = b.omega_rad_per_s = {0.0, 0.0};
  t.bodies[1].x_m = t.bodies[1].y_m = {0.0, 1e-6};
  const auto c = TraceColumns(t);
  CHECK(std::count(c.begin(), c.end(), "a.theta_rad") == 1);
  CHECK(std::count(c.begin(), c.end(), "a.x_m") == 0);
  CHECK(std::count(c.begin(), c.end(), "b.x_m") == 1);
  CHECK(std::count(c.begin(), c.end(), "b.y_m") == 1);
}

TEST_CASE("a calibration trace target names a real column, a mesh's with its name", "[signals]") {
  for (const char* ok : {"dte_um", "x_rel_m", "mesh_force_kN", "omega_avg_rad_per_s", "F_n_N", "stage2.dte_um",
                         "stage2.F_mesh_N"})
    CHECK(IsTargetColumn(ok));
  for (const char* bad : {"t_s", "I_c", "dte", "stage2.I_c", ".dte_um", "stage2.theta_rad", "stage2.t_s"})
    CHECK(!IsTargetColumn(bad));
}
