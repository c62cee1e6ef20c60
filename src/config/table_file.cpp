#include "gearilc/config/table_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "gearilc/config/error.hpp"
#include "gearilc/config/lexical.hpp"

namespace gearilc::config {

namespace {

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// the fields of a line with the 1-based column where each starts
std::vector<std::pair<std::string, int>> Split(const std::string& line) {
  std::vector<std::pair<std::string, int>> f;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    const std::string raw = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto lead = raw.find_first_not_of(" \t");
    f.push_back({Trim(raw), static_cast<int>(start + (lead == std::string::npos ? 0 : lead)) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return f;
}

[[noreturn]] void Fail(const std::string& path, int line, int col, const std::string& key, const std::string& msg) {
  throw ConfigError(path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + key + ": " + msg);
}

// the file's lines, bounded, a UTF-8 byte-order mark skipped; \n, \r\n and a lone \r end a line
std::vector<std::string> Lines(const std::string& path, const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": " + key + ": cannot open the table");  // no position to show
  // the whole file, bounded: a table is rows of a few numbers, not a data dump
  constexpr std::streamoff kMaxBytes = 64 << 20;
  constexpr std::size_t kMaxLine = 64 << 10;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > kMaxBytes)
    Fail(path, 1, 1, key, "the table is " + std::to_string(size >> 20) + " MiB (at most 64 MiB: a table is a few "
                          "thousand rows of numbers)");
  in.seekg(0);
  std::string content(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)), '\0');
  in.read(content.data(), static_cast<std::streamsize>(content.size()));
  if (content.rfind("\xEF\xBB\xBF", 0) == 0) content.erase(0, 3);  // a UTF-8 byte-order mark (Excel's "CSV UTF-8")
  if (content.rfind("\xFF\xFE", 0) == 0 || content.rfind("\xFE\xFF", 0) == 0)
    Fail(path, 1, 1, key, "the table is UTF-16 (it starts with a UTF-16 byte-order mark): save it as UTF-8 or ASCII");
  // line ends: \n, \r\n, and a lone \r (classic Mac OS, some instrument exports) alike
  std::vector<std::string> lines;
  for (std::size_t i = 0, start = 0; i <= content.size(); ++i) {
    if (i < content.size() && content[i] != '\n' && content[i] != '\r') continue;
    if (i - start > kMaxLine)
      Fail(path, static_cast<int>(lines.size()) + 1, 1, key,
           "this line is " + std::to_string(i - start) + " characters long (at most 65536: is it a table?)");
    lines.push_back(content.substr(start, i - start));
    if (i + 1 < content.size() && content[i] == '\r' && content[i + 1] == '\n') ++i;
    start = i + 1;
  }
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

}  // namespace

std::vector<std::string> CsvHeader(const std::string& path, const std::string& key) {
  for (const auto& line : Lines(path, key)) {
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> names;
    for (const auto& f : Split(line)) names.push_back(f.first);
    return names;
  }
  return {};
}

CsvTable ReadCsv(const std::string& path, const std::vector<std::string>& columns, const std::string& key) {
  CsvTable t;
  t.path = path;
  t.columns = columns;
  const std::vector<std::string> lines = Lines(path, key);
  std::size_t next_line = 0;
  std::string wanted;
  for (const auto& c : columns) wanted += (wanted.empty() ? "" : ",") + c;
  std::vector<int> index;  // the field of each column asked for
  std::size_t n_fields = 0;
  std::string line;
  int line_no = 0;
  while (next_line < lines.size()) {
    line = lines[next_line++];
    ++line_no;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const auto fields = Split(line);
    if (index.empty()) {
      // the header: every column asked for, by name
      n_fields = fields.size();
      for (const auto& c : columns) {
        int found = -1;
        for (std::size_t i = 0; i < fields.size(); ++i)
          if (fields[i].first == c) found = static_cast<int>(i);
        if (found < 0) {
          std::string have;
          for (const auto& f : fields) have += (have.empty() ? "" : ",") + f.first;
          Fail(path, line_no, 1, key, "the header has no column '" + c + "' (expected " + wanted + ", got " + have + ")");
        }
        index.push_back(found);
      }
      continue;
    }
    if (fields.size() != n_fields)
      Fail(path, line_no, 1, key,
           "this row has " + std::to_string(fields.size()) + " fields, the header " + std::to_string(n_fields));
    std::vector<double> row;
    std::vector<int> at;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const auto& [text, col] = fields[static_cast<std::size_t>(index[c])];
      if (!IsDecimalNumber(text))
        Fail(path, line_no, col, key, columns[c] + ": expected a number, got '" + Shorten(text) + "'");
      double v = 0.0;
      const char* first = text.data() + (text[0] == '+' ? 1 : 0);
      const auto r = std::from_chars(first, text.data() + text.size(), v);
      if (r.ec != std::errc() || !std::isfinite(v))
        Fail(path, line_no, col, key, columns[c] + ": '" + Shorten(text) + "' is not a finite number");
      row.push_back(v);
      at.push_back(col);
    }
    t.rows.push_back(std::move(row));
    t.at.push_back(std::move(at));
    t.lines.push_back(line_no);
  }
  if (index.empty()) Fail(path, 1, 1, key, "the table is empty (expected the header " + wanted + ")");
  if (t.rows.empty()) Fail(path, line_no, 1, key, "the table has a header but no rows");
  return t;
}

void FailRow(const CsvTable& t, const TableProblem& p, const std::string& key) {
  const std::size_t row = std::min(p.row, t.rows.size() - 1);
  const std::size_t col = std::min<std::size_t>(static_cast<std::size_t>(p.column), t.columns.size() - 1);
  Fail(t.path, t.lines[row], t.at[row][col], key, t.columns[col] + ": " + p.message);
}

}  // namespace gearilc::config
