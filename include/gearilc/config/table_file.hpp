#pragma once
// The CSV tables a config may name (a stiffness over one mesh period, a TE over one pinion
// revolution, a speed profile, a disturbance): a header line naming the columns, then one
// row of plain decimals per line; blank lines and lines starting with '#' are skipped and
// columns beyond the named ones are ignored. Every problem is a one-line ConfigError
//   data/k.csv:17:12: stiffness.table_file: k_N_per_m: the stiffness must be positive
// naming the CSV, its line and column, the config key that named it and the column.

#include <string>
#include <vector>

#include "gearilc/model/invalid.hpp"

namespace gearilc::config {

struct CsvTable {
  std::string path;                       // as opened
  std::vector<std::string> columns;       // the columns asked for
  std::vector<std::vector<double>> rows;  // the values of those columns, row by row
  std::vector<int> lines;                 // the 1-based line of each row
  std::vector<std::vector<int>> at;       // the 1-based character column of each value
};

// the header's column names by ReadCsv's own rules (the first line that is not blank or a
// comment; empty for a file without one)
std::vector<std::string> CsvHeader(const std::string& path, const std::string& key);
// reads the columns named, in that order; key names the config key in messages
CsvTable ReadCsv(const std::string& path, const std::vector<std::string>& columns, const std::string& key);

// a problem the model's check found in a row, as `path:line:col: key: column: message`
[[noreturn]] void FailRow(const CsvTable& table, const TableProblem& problem, const std::string& key);

}  // namespace gearilc::config
