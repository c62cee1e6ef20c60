#pragma once
// gearsim fmu: the FMI 2.0 co-simulation archive of a config's plant. The archive holds
//   modelDescription.xml       the variables of FmuVariables (io/fmu_model.hpp)
//   binaries/linux64/gearsim.so  the FMU's shared library (apps/fmu), the same for every config
//   resources/config.yaml      the resolved config, and resources/tables/ the CSV tables it names
// stored in a zip without compression; its bytes depend on the config and the library alone
// (no date), so the same config gives the same FMU.

#include <string>
#include <utility>
#include <vector>

#include "gearilc/io/config.hpp"
#include "gearilc/io/fmu_model.hpp"

namespace gearilc::io {

// the model's identifier (binaries/linux64/<it>.so) and the GUID's prefix
inline constexpr const char* kFmuModelIdentifier = "gearsim";
// the GUID of a config's FMU: its config hash (the library checks it at instantiation)
std::string FmuGuid(const Config& config);

// modelDescription.xml of a config's FMU
std::string FmuModelDescription(const Config& config, const std::vector<FmuVariable>& variables);

// a zip archive of (name, bytes) entries, stored; CRC-32 as zip computes it
std::string ZipStored(const std::vector<std::pair<std::string, std::string>>& files);
unsigned long Crc32(const std::string& bytes);

// the resolved config an FMU carries, its table files renamed into resources/tables/: the
// YAML text and the (archive name, bytes) of each table; throws std::runtime_error naming a
// table that cannot be read
struct FmuResources {
  std::string config_yaml;
  std::vector<std::pair<std::string, std::string>> tables;
};
FmuResources CarriedResources(const Config& config);

// write the FMU to path: a temporary file beside it, fsynced and renamed over it. An
// existing file is replaced only when it is an FMU gearsim wrote, or with force
// (OutputRefused otherwise); an IO failure throws std::runtime_error naming the path
void WriteFmu(const Config& config, const std::string& library_bytes, const std::string& path, bool force);

}  // namespace gearilc::io
