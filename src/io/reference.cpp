#include "gearilc/io/reference.hpp"

#include "gearilc/reference_data.hpp"  // generated from data/reference.json

namespace gearilc::io {

const nlohmann::ordered_json& Reference() {
  static const nlohmann::ordered_json j = nlohmann::ordered_json::parse(kReferenceJson);
  return j;
}

const nlohmann::ordered_json& PaperTable2(const std::string& key) {
  static const nlohmann::ordered_json none;
  const auto& t = Reference()["paper"]["table2"];
  return t.contains(key) ? t[key] : none;
}

std::string ConventionsTable2(const std::string& key) {
  const auto& t = Reference()["conventions"]["table2"];
  return t.contains(key) ? t[key].get<std::string>() : std::string();
}

}  // namespace gearilc::io
