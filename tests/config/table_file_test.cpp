// CSV tables: the header names the columns, every problem names the file, line and column.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "gearilc/io/config.hpp"
#include "gearilc/io/nominal.hpp"
#include "gearilc/config/table_file.hpp"

using namespace gearilc;

namespace {
std::string Write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("gearsim_table_" + name + ".csv");
  std::ofstream(path) << text;
  return path.string();
}
std::string ErrorOf(const std::string& path, std::vector<std::string> cols) {
  try {
    config::ReadCsv(path, cols, "task.table_file");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a table is read by its header's names, comments and extra columns skipped", "[table_file]") {
  const auto p = Write("ok", "# exported\nspeed_rpm, t_s ,note\n\n0,0,a\n1000,0.5,b\n# end\n200,0.8,c\n");
  const auto t = config::ReadCsv(p, {"t_s", "speed_rpm"}, "task.table_file");
  REQUIRE(t.rows.size() == 3);
  CHECK(t.rows[1][0] == 0.5);
  CHECK(t.rows[1][1] == 1000.0);
  CHECK(t.lines[2] == 7);
  CHECK(t.at[2][0] == 5);
}

TEST_CASE("bad tables name the file, the line, the column and the key", "[table_file]") {
  const auto missing_col = Write("cols", "t_s,speed\n0,0\n");
  CHECK(ErrorOf(missing_col, {"t_s", "speed_rpm"}) ==
        missing_col + ":1:1: task.table_file: the header has no column 'speed_rpm' (expected t_s,speed_rpm, got t_s,speed)");
  const auto nan = Write("nan", "t_s,speed_rpm\n0,0\n0.5,nan\n");
  CHECK(ErrorOf(nan, {"t_s", "speed_rpm"}) ==
        nan + ":3:5: task.table_file: speed_rpm: expected a number, got 'nan'");
  const auto short_row = Write("short", "t_s,speed_rpm\n0,0\n0.5\n");
  CHECK(ErrorOf(short_row, {"t_s", "speed_rpm"}) == short_row + ":3:1: task.table_file: this row has 1 fields, the header 2");
  const auto empty = Write("empty", "# nothing\n");
  CHECK(ErrorOf(empty, {"t_s"}).find(":1:1: task.table_file: the table is empty") != std::string::npos);
  CHECK(ErrorOf("/nonexistent/x.csv", {"t_s"}) == "/nonexistent/x.csv: task.table_file: cannot open the table");
  const auto p = Write("rows", "t_s,speed_rpm\n0,0\n0.5,10\n0.4,10\n");
  const auto t = config::ReadCsv(p, {"t_s", "speed_rpm"}, "task.table_file");
  try {
    config::FailRow(t, TableProblem{2, 0, "t_s must increase strictly from row to row"}, "task.table_file");
    FAIL("no throw");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()) == p + ":4:1: task.table_file: t_s: t_s must increase strictly from row to row");
  }
}

TEST_CASE("long lines, byte-order marks and CR line ends: read or named, never a crash", "[table_file]") {
  // a 10 MB line (std::regex recursed per character here, and overflowed the stack)
  const auto huge = Write("huge", "t_s,speed_rpm\n0," + std::string(10 << 20, '7') + "\n");
  const std::string e1 = ErrorOf(huge, {"t_s", "speed_rpm"});
  CHECK_THAT(e1, Catch::Contains("gearsim_table_huge.csv:2:1: task.table_file: this line is 10485762 characters"));
  // a long number that fits a line: refused by its length, shortened in the message
  const auto long_number = Write("longnum", "t_s,speed_rpm\n0,0." + std::string(30000, '0') + "3\n");
  const std::string e2 = ErrorOf(long_number, {"t_s", "speed_rpm"});
  CHECK_THAT(e2, Catch::Contains(":2:3: task.table_file: speed_rpm: expected a number") &&
                     Catch::Contains("(30003 characters)"));
  CHECK(e2.size() < 300);
  // Excel's "CSV UTF-8" starts with a byte-order mark: skipped, the header still found
  const auto bom = Write("bom", "\xEF\xBB\xBFt_s,speed_rpm\n0,0\n1,1000\n");
  CHECK(config::ReadCsv(bom, {"t_s", "speed_rpm"}, "k").rows.size() == 2);
  const auto utf16 = Write("utf16", std::string("\xFF\xFEt\0_\0", 6));
  CHECK_THAT(ErrorOf(utf16, {"t_s"}), Catch::Contains("UTF-16"));
  // CR-only (classic Mac) and CRLF line ends read like LF, the line numbers too
  for (const std::string eol : {"\r", "\r\n"}) {
    const auto p = Write("eol", "t_s,speed_rpm" + eol + "0,0" + eol + "1,x" + eol);
    CHECK_THAT(ErrorOf(p, {"t_s", "speed_rpm"}), Catch::Contains(":3:3: task.table_file: speed_rpm: expected a number"));
  }
}

TEST_CASE("table values obey the range of the keys they replace; an empty table path is named", "[table_file]") {
  auto error_of = [](const std::vector<std::string>& sets) {
    try {
      (void)LoadNominalConfig(sets);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // a TE of 1e300 um ran 40 s and failed with a 300-digit number; refused at load, at its cell
  const auto te = Write("te_huge", "pinion_angle_rad,te_um\n0,1\n2,1e300\n4,2\n");
  CHECK_THAT(error_of({"transmission_error.table_file=" + te}),
             Catch::Contains("gearsim_table_te_huge.csv:3:3: transmission_error.table_file: te_um: like "
                             "transmission_error.harmonics[].amplitude_um, must lie in [-1000, 1000] (got 1e+300)"));
  // a stiffness table typed in N/um (values ~300): below the key's sanity bound
  const auto k = Write("k_nperum", "mesh_phase_rad,k_N_per_m\n0,250\n2,300\n4,280\n");
  CHECK_THAT(error_of({"stiffness.model=table", "stiffness.table_file=" + k}),
             Catch::Contains(":2:3: stiffness.table_file: k_N_per_m: like stiffness.mean_N_per_m") &&
                 Catch::Contains("sanity bound"));
  const auto speed = Write("speed_huge", "t_s,speed_rpm\n0,0\n1,1e300\n3,100\n");
  CHECK_THAT(error_of({"task.profile=table", "task.table_file=" + speed}),
             Catch::Contains(":3:3: task.table_file: speed_rpm: like task.speed_rpm"));
  CHECK_THAT(error_of({"task.profile=table", "task.table_file=\"\""}),
             Catch::Contains("task.table_file=\"\": the path is empty"));
}

TEST_CASE("a row with more fields than the header is refused", "[table_file]") {
  const auto p = Write("long", "t_s,speed_rpm\n0,0\n0.5,10,7\n");
  CHECK(ErrorOf(p, {"t_s", "speed_rpm"}) == p + ":3:1: task.table_file: this row has 3 fields, the header 2");
  // an exponent without digits is no number (from_chars would read "1e" as 1)
  const auto e = Write("exp", "t_s,speed_rpm\n0,0\n1,1e\n");
  CHECK(ErrorOf(e, {"t_s", "speed_rpm"}) == e + ":3:3: task.table_file: speed_rpm: expected a number, got '1e'");
}
