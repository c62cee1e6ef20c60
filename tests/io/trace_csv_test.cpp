// CSV traces round-trip every double (%.17g) and name their units in the header.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gearilc/io/trace_csv.hpp"

using namespace gearilc;

TEST_CASE("a trace CSV has 18 named columns and doubles that read back exactly", "[io][csv]") {
  TrialResult r;
  Observation o{1.0 / 3.0, 0.1, 2e-6, 2.5e8, 100.0, 100.0, 2500.0, 5.0, 1, -1};
  r.trace.Append(0.0001, 160e-6 / 3.0, 0.01, 3.0, 100.0, o);
  const std::string path = (std::filesystem::temp_directory_path() / "gearsim_trace_test.csv").string();
  io::WriteTraceCsv(path, r);
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  CHECK(header.rfind("t_s,x_rel_m,v_rel_m_per_s,", 0) == 0);
  CHECK(std::count(header.begin(), header.end(), ',') == 17);
  CHECK(header.find(",F_cmd_N,T_pinion_N_m,T_gear_N_m") != std::string::npos);
  std::stringstream ss(row);
  std::string cell;
  std::getline(ss, cell, ',');
  std::getline(ss, cell, ',');
  CHECK(std::stod(cell) == 160e-6 / 3.0);
  CHECK(row.find(",1,-1,5,0,0") != std::string::npos);  // I_c, s_c, then F_cmd = F_c and no torques
  std::filesystem::remove(path);
}

TEST_CASE("the inputs CSV has the time and one column per trial", "[io][csv]") {
  const std::string csv = io::InputsCsv({{0.0, 0.0}, {0.5, -0.25}}, 10.0);
  CHECK(csv == "t_s,u_exec_0_kN,u_exec_1_kN\n0,0,0.5\n0.10000000000000001,0,-0.25\n");
}
