#include "gearilc/io/nominal.hpp"

#include "gearilc/nominal_config_data.hpp"

namespace gearilc {

const std::string& NominalConfigText() {
  static const std::string text(generated::kNominalYaml);
  return text;
}

Config LoadNominalConfig(const std::vector<std::string>& overrides) {
  return LoadConfigFromString(NominalConfigText(), kNominalSourceName, overrides);
}

}  // namespace gearilc
