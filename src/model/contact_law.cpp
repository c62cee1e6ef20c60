#include "gearilc/model/contact_law.hpp"

#include <stdexcept>

namespace gearilc {

const std::vector<ContactLawEntry>& ContactLaws() {
  static const std::vector<ContactLawEntry> laws = {
      {"unilateral", [] { return std::unique_ptr<ContactLaw>(new UnilateralContact); }},
      {"linear", [] { return std::unique_ptr<ContactLaw>(new LinearContact); }},
  };
  return laws;
}

std::vector<std::string> ContactLawNames() {
  std::vector<std::string> names;
  for (const auto& l : ContactLaws()) names.emplace_back(l.name);
  return names;
}

std::unique_ptr<ContactLaw> MakeContactLaw(const std::string& name) {
  for (const auto& l : ContactLaws())
    if (name == l.name) return l.make();
  throw std::invalid_argument("unknown contact law '" + name + "'");
}

}  // namespace gearilc
