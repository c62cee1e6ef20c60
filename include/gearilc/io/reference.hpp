#pragma once
// The published figures gearsim is compared with, from data/reference.json (embedded in
// the library at build time; scripts/plot.py reads the same file): the paper's Tables 1-2
// and Sections 3.5-3.6, and the independent implementation of docs/model.md.

#include <nlohmann/json.hpp>

#include <string>

namespace gearilc::io {

// the whole file, parsed once
const nlohmann::ordered_json& Reference();
// the paper's Table 2 row of a case or controller key (full, no_tvms, pid, cf_ilc, ...), or null
const nlohmann::ordered_json& PaperTable2(const std::string& key);
// the independent implementation's figures (docs/model.md) for an ablation case, as printed there ("" when none)
std::string ConventionsTable2(const std::string& key);

}  // namespace gearilc::io
