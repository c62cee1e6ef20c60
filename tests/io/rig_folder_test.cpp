// The rig folder's files: the input and record CSVs read back exactly; a record at another
// rate is resampled onto the grid, with a warning; a record that does not span the grid is
// refused at its file; the journal drops a line cut by a crash, and the next append
// truncates it away; the measures are checked.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "gearilc/config/error.hpp"
#include "gearilc/io/rig_folder.hpp"

using namespace gearilc;
namespace fs = std::filesystem;

namespace {

std::string Temp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gearsim_rig_folder_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return (d / name).string();
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST_CASE("a record on the grid reads back exactly; another rate is resampled", "[rig_folder]") {
  const std::vector<std::string> one = {""};
  RigRecord r;
  r.meshes.resize(1);
  r.meshes[0].dte_um = {1.0 / 3.0, 2.5, -7.25, 1e-17, 4.0};
  r.meshes[0].force_kN = {0.1, 0.2, 0.3, 0.4, 0.5};
  const std::string path = Temp("grid.csv");
  Write(path, io::RigRecordCsv(r, one, 2.0));  // 5 samples at 2 Hz: 0 .. 2 s
  std::string warning;
  const RigRecord back = io::ReadRigRecord(path, 5, 2.0, one, &warning);
  CHECK(back.meshes[0].dte_um == r.meshes[0].dte_um);
  CHECK(back.meshes[0].force_kN == r.meshes[0].force_kN);
  CHECK(warning.empty());
  // at 4 Hz, a ramp: the grid's values by interpolation
  Write(path, "t_s,dte_um\n0,0\n0.25,1\n0.5,2\n0.75,3\n1,4\n1.25,5\n1.5,6\n1.75,7\n2,8\n");
  const RigRecord fine = io::ReadRigRecord(path, 5, 2.0, one, &warning);
  CHECK(fine.meshes[0].dte_um == std::vector<double>{0, 2, 4, 6, 8});
  CHECK(fine.meshes[0].force_kN.empty());
  CHECK(warning.find("resampled") != std::string::npos);
  Write(path, "t_s,dte_um\n0,0\n0.5,1\n1,2\n");
  CHECK_THROWS_WITH(io::ReadRigRecord(path, 5, 2.0, one, nullptr), Catch::Contains("spans"));
  Write(path, "t_s,dte_um\n0,0\n0.5,x\n");
  CHECK_THROWS_AS(io::ReadRigRecord(path, 5, 2.0, one, nullptr), ConfigError);
  CHECK(io::RigInputCsv({{0.5, -0.25}}, {"u_kN"}, 10.0) == "t_s,u_kN\n0,0.5\n0.10000000000000001,-0.25\n");
}

TEST_CASE("several meshes: a column pair per mesh by name, a force column where the rig has one", "[rig_folder]") {
  const std::vector<std::string> two = {"stage1", "stage2"};
  RigRecord r;
  r.meshes.resize(2);
  r.meshes[0].dte_um = {1, 2, 3};
  r.meshes[1].dte_um = {-1, -2, -3};
  r.meshes[1].force_kN = {0.5, 0.25, 0.125};
  const std::string path = Temp("two.csv");
  const std::string csv = io::RigRecordCsv(r, two, 1.0);
  CHECK(csv.substr(0, csv.find('\n')) == "t_s,stage1.dte_um,stage2.dte_um,stage2.mesh_force_kN");
  Write(path, csv);
  const RigRecord back = io::ReadRigRecord(path, 3, 1.0, two, nullptr);
  CHECK(back.meshes[0].dte_um == r.meshes[0].dte_um);
  CHECK(back.meshes[0].force_kN.empty());
  CHECK(back.meshes[1].dte_um == r.meshes[1].dte_um);
  CHECK(back.meshes[1].force_kN == r.meshes[1].force_kN);
  // columns in any order, others ignored (a trace.csv reads); a mesh's DTE missing is named
  Write(path, "t_s,x,stage2.dte_um,stage1.dte_um\n0,9,4,1\n1,9,5,2\n2,9,6,3\n");
  const RigRecord any = io::ReadRigRecord(path, 3, 1.0, two, nullptr);
  CHECK(any.meshes[1].dte_um == std::vector<double>{4, 5, 6});
  Write(path, "t_s,stage1.dte_um\n0,1\n1,2\n2,3\n");
  CHECK_THROWS_WITH(io::ReadRigRecord(path, 3, 1.0, two, nullptr), Catch::Contains("stage2.dte_um"));
  // the force columns are found by the table reader's own rules: an indented comment before
  // the header, a tab after a name, lone CR line ends (they were missed, the force estimated)
  Write(path, "  # rig export\rt_s,stage1.dte_um,stage1.mesh_force_kN\t,stage2.dte_um\r0,1,7,4\r1,2,8,5\r2,3,9,6\r");
  const RigRecord cr = io::ReadRigRecord(path, 3, 1.0, two, nullptr);
  CHECK(cr.meshes[0].force_kN == std::vector<double>{7, 8, 9});
  CHECK(cr.meshes[1].dte_um == std::vector<double>{4, 5, 6});
  CHECK(io::RigInputCsv({{0.5}, {-2.0}}, {"loa1.u_kN", "motor.T_N_m"}, 10.0) == "t_s,loa1.u_kN,motor.T_N_m\n0,0.5,-2\n");
  // measures: one object per mesh by name, every mesh's
  const std::string mpath = Temp("m2.json");
  Write(mpath, R"({"stage1": {"contact_loss_pct": 1, "reengagements": 2, "mesh_force_peak_kN": 3},
                   "stage2": {"contact_loss_pct": 4, "reengagements": 5, "mesh_force_peak_kN": 6}})");
  const auto m = io::ReadRigMeasures(mpath, two);
  REQUIRE(m.size() == 2);
  CHECK(m[1].reengagements == 5);
  CHECK(m[1].mesh_force_peak_kN == 6);
  Write(mpath, R"({"stage1": {"contact_loss_pct": 1, "reengagements": 2, "mesh_force_peak_kN": 3}})");
  CHECK_THROWS_WITH(io::ReadRigMeasures(mpath, two), Catch::Contains("stage2: missing"));
  Write(mpath, R"({"stage1": {"contact_loss_pct": 1, "reengagements": 2.5, "mesh_force_peak_kN": 3},
                   "stage2": {"contact_loss_pct": 4, "reengagements": 5, "mesh_force_peak_kN": 6}})");
  CHECK_THROWS_WITH(io::ReadRigMeasures(mpath, two), Catch::Contains("stage1.reengagements: a whole count"));
  Write(mpath, R"({"contact_loss_pct": 1, "reengagements": 2, "mesh_force_peak_kN": 3})");
  CHECK_THROWS_WITH(io::ReadRigMeasures(mpath, two), Catch::Contains("not a mesh"));
}

TEST_CASE("the journal drops a cut line, and the next append truncates it away", "[rig_folder]") {
  const std::string dir = fs::path(Temp("j")).parent_path() / "journal";
  fs::remove_all(dir);
  fs::create_directories(dir);
  io::AppendRigJournal(dir, io::Json{{"trial", 0}, {"retained", true}});
  io::AppendRigJournal(dir, io::Json{{"trial", 1}, {"retained", false}});
  {
    std::ofstream out(fs::path(dir) / "trials.jsonl", std::ios::app);
    out << "{\"trial\": 2, \"reta";  // a crash mid-line
  }
  CHECK(io::ReadRigJournal(dir).size() == 2);
  io::AppendRigJournal(dir, io::Json{{"trial", 2}, {"retained", true}});
  const auto lines = io::ReadRigJournal(dir);
  REQUIRE(lines.size() == 3);
  CHECK(lines[2].at("trial") == 2);
  CHECK(lines[2].at("retained") == true);
}

TEST_CASE("a damaged line inside the journal is refused, and nothing is changed", "[rig_folder]") {
  const std::string dir = fs::path(Temp("j")).parent_path() / "damaged";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string text = "{\"trial\": 0, \"retained\": true}\nnot json\n{\"trial\": 2, \"retained\": true}\n";
  Write((fs::path(dir) / "trials.jsonl").string(), text);
  CHECK_THROWS_WITH(io::ReadRigJournal(dir), Catch::Contains("trials.jsonl:2: not a journal line"));
  CHECK_THROWS(io::AppendRigJournal(dir, io::Json{{"trial", 3}}));
  std::ifstream in(fs::path(dir) / "trials.jsonl");
  const std::string after((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(after == text);
}

TEST_CASE("measures are checked, each named", "[rig_folder]") {
  const std::string path = Temp("m.json");
  Write(path, R"({"contact_loss_pct": 3.1, "reengagements": 30, "mesh_force_peak_kN": 6.4})");
  const RigMeasures m = io::ReadRigMeasures(path, {""}).at(0);
  CHECK(m.contact_loss_pct == 3.1);
  CHECK(m.reengagements == 30);
  Write(path, R"({"contact_loss_pct": 3.1, "reengagements": 2.5, "mesh_force_peak_kN": 6.4})");
  CHECK_THROWS_WITH(io::ReadRigMeasures(path, {""}), Catch::Contains("reengagements"));
  Write(path, R"({"contact_loss_pct": 3.1, "reengagements": 2, "peak": 6.4})");
  CHECK_THROWS_WITH(io::ReadRigMeasures(path, {""}), Catch::Contains("peak: not a measure"));
  Write(path, R"({"contact_loss_pct": 130, "reengagements": 2, "mesh_force_peak_kN": 6.4})");
  CHECK_THROWS_WITH(io::ReadRigMeasures(path, {""}), Catch::Contains("at most 100"));
}
