// CSV traces round-trip every double (%.17g) and name their units in the header.

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/signals.hpp"
#include "gearilc/io/trace_csv.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("a trace CSV has 20 named columns and doubles that read back exactly", "[io][csv]") {
  TrialResult r;
  Observation o{1.0 / 3.0, 0.1, 2e-6, 2.5e8, 100.0, 100.0, 2500.0, 5.0, 1, -1};
  r.trace.Append(0.0001, 160e-6 / 3.0, 0.01, 3.0, 100.0, o);
  const std::string path = (std::filesystem::temp_directory_path() / "gearsim_trace_test.csv").string();
  io::WriteTraceCsv(path, r);
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  // gearsim 1.x's 18 columns in their places, then the derived views
  CHECK(header == "t_s,x_rel_m,v_rel_m_per_s,theta_avg_rad,omega_avg_rad_per_s,x_gap_m,e_m,k_t_N_per_m,F_n_N,F_mesh_N,"
                  "F_load_N,F_c_N,a_ctrl_rad_per_s2,I_c,s_c,F_cmd_N,T_pinion_N_m,T_gear_N_m,dte_um,mesh_force_kN");
  std::stringstream ss(row);
  std::vector<std::string> cells;
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  REQUIRE(cells.size() == 20);
  CHECK(std::stod(cells[1]) == 160e-6 / 3.0);
  CHECK(row.find(",1,-1,5,0,0,") != std::string::npos);  // I_c, s_c, then F_cmd = F_c and no torques
  CHECK(std::stod(cells[18]) == 160e-6 / 3.0 * 1e6);
  CHECK(std::stod(cells[19]) == 100.0 * 1e-3);  // F_mesh in kN
  std::filesystem::remove(path);
}

TEST_CASE("the inputs CSV has the time and one column per trial", "[io][csv]") {
  const std::string csv = io::InputsCsv({{0.0, 0.0}, {0.5, -0.25}}, 10.0);
  CHECK(csv == "t_s,u_exec_0_kN,u_exec_1_kN\n0,0,0.5\n0.10000000000000001,0,-0.25\n");
}

TEST_CASE("a drivetrain's trace CSV has every column of the signal table, values exact", "[io][csv]") {
  const TrialOutcome o = RunTrial(testing::SmallDrivetrain(), "t", false);
  const Trace& t = o.result.trace;
  const std::string path = (std::filesystem::temp_directory_path() / "gearsim_trace_dt_test.csv").string();
  io::WriteTraceCsv(path, o.result);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  // every table entry of the flat trace, each mesh, body and shaft, by its prefixed column
  std::vector<std::string> expected;
  auto add = [&](const std::string& prefix, const auto& owner, const auto& table) {
    for (const auto& s : table)
      if (s.Present(owner)) expected.push_back(prefix + s.Column());
  };
  add("", t, TraceSignals());
  for (const auto& m : t.meshes) add(m.name + ".", m, MeshSignals());
  for (const auto& b : t.bodies) add(b.name + ".", b, BodySignals());
  for (const auto& s : t.shafts) add(s.name + ".", s, ShaftSignals());
  CHECK(header == expected);
  CHECK(std::count(header.begin(), header.end(), "p1.x_m") == 1);      // on a bearing
  CHECK(std::count(header.begin(), header.end(), "motor.x_m") == 0);   // not
  CHECK(std::count(header.begin(), header.end(), "s1.torque_N_m") == 1);
  CHECK(std::count(header.begin(), header.end(), "stage2.theta_avg_rad") == 1);
  // row 5 read back: each column equals the table's values of its owner (%.17g round-trips)
  for (int k = 0; k < 5; ++k) std::getline(in, line);
  std::vector<double> row;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) row.push_back(std::stod(line));
  REQUIRE(row.size() == header.size());
  std::size_t j = 0;
  auto check = [&](const auto& owner, const auto& table) {
    for (const auto& s : table)
      if (s.Present(owner)) CHECK(row[j++] == s.Values(owner, t.size())[4]);
  };
  check(t, TraceSignals());
  for (const auto& m : t.meshes) check(m, MeshSignals());
  for (const auto& b : t.bodies) check(b, BodySignals());
  for (const auto& s : t.shafts) check(s, ShaftSignals());
  std::filesystem::remove(path);
}
