// gearsim fmu: modelDescription.xml from the FMU's variables, the carried config and its
// tables, a stored zip, written beside its path and renamed in.

#include "gearilc/io/fmu_archive.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "gearilc/io/keys.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/version.hpp"

namespace gearilc::io {

namespace fs = std::filesystem;

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

void Put16(std::string* s, unsigned v) {
  s->push_back(static_cast<char>(v & 0xff));
  s->push_back(static_cast<char>((v >> 8) & 0xff));
}
void Put32(std::string* s, unsigned long v) {
  Put16(s, static_cast<unsigned>(v & 0xffff));
  Put16(s, static_cast<unsigned>((v >> 16) & 0xffff));
}

// the key a leaf of the resolved YAML is read by (a drivetrain mesh's through its section)
const config::Key* LeafKey(const std::string& path) {
  std::string p = path;
  if (const auto inner = config::MeshSectionPath(path)) p = *inner;
  const auto parsed = config::ParseKeyPath(p);
  return parsed ? config::FindKey(parsed->table_path) : nullptr;
}

void RenameTables(YAML::Node node, const std::string& path, FmuResources* out) {
  if (node.IsMap()) {
    for (auto kv : node) {
      const std::string key = kv.first.as<std::string>();
      RenameTables(kv.second, path.empty() ? key : path + "." + key, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) RenameTables(node[i], path + "[" + std::to_string(i) + "]", out);
  } else if (node.IsScalar()) {
    const config::Key* key = LeafKey(path);
    const std::string file = node.as<std::string>();
    if (!key || key->kind != config::Kind::kPath || file.empty()) return;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error(file + ": cannot read the table " + path + " names");
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string name = "tables/" + std::to_string(out->tables.size()) + "_" + fs::path(file).filename().string();
    out->tables.emplace_back("resources/" + name, bytes.str());
    node = name;
  }
}

// an FMU gearsim wrote: its first zip entry is a stored modelDescription.xml whose tool is gearsim
bool IsGearsimFmu(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(30, '\0');
  if (!in.read(head.data(), 30)) return false;
  auto u16 = [&](std::size_t at) {
    return static_cast<unsigned>(static_cast<unsigned char>(head[at])) |
           (static_cast<unsigned>(static_cast<unsigned char>(head[at + 1])) << 8);
  };
  auto u32 = [&](std::size_t at) { return static_cast<unsigned long>(u16(at)) | (static_cast<unsigned long>(u16(at + 2)) << 16); };
  if (u32(0) != 0x04034b50UL || u16(8) != 0) return false;  // a local header, stored
  const std::size_t name_len = u16(26), extra_len = u16(28), size = u32(18);
  if (size > (std::size_t{1} << 24)) return false;
  std::string rest(name_len + extra_len + size, '\0');
  if (!in.read(rest.data(), static_cast<std::streamsize>(rest.size()))) return false;
  if (rest.substr(0, name_len) != "modelDescription.xml") return false;
  return rest.find("generationTool=\"gearsim ", name_len + extra_len) != std::string::npos;
}

}  // namespace

std::string FmuGuid(const Config& config) {
  // the config and the gearsim that describes it (a release may describe the same config otherwise)
  return std::string(kFmuModelIdentifier) + "-" + ConfigHash(config) + "-" + Fnv1a(kVersion);
}

unsigned long Crc32(const std::string& bytes) {
  static const std::array<unsigned long, 256> table = [] {
    std::array<unsigned long, 256> t{};
    for (unsigned long n = 0; n < 256; ++n) {
      unsigned long c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320UL ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  unsigned long c = 0xFFFFFFFFUL;
  for (unsigned char b : bytes) c = table[(c ^ b) & 0xff] ^ (c >> 8);
  return c ^ 0xFFFFFFFFUL;
}

std::string ZipStored(const std::vector<std::pair<std::string, std::string>>& files) {
  // local headers with their data, then the central directory and its end record; the DOS
  // date is 1980-01-01 00:00 so the bytes depend on the contents alone
  std::string zip, central;
  const unsigned kTime = 0, kDate = (0 << 9) | (1 << 5) | 1;
  for (const auto& [name, data] : files) {
    if (data.size() >= 0xFFFFFFFFUL || zip.size() >= 0xFFFFFFFFUL || name.size() > 0xFFFF)
      throw std::runtime_error("an FMU entry over 4 GiB needs Zip64, which gearsim does not write");
    const unsigned long crc = Crc32(data), offset = zip.size();
    Put32(&zip, 0x04034b50UL);
    Put16(&zip, 20);  // version needed: 2.0
    Put16(&zip, 0);   // flags
    Put16(&zip, 0);   // stored
    Put16(&zip, kTime);
    Put16(&zip, kDate);
    Put32(&zip, crc);
    Put32(&zip, data.size());
    Put32(&zip, data.size());
    Put16(&zip, static_cast<unsigned>(name.size()));
    Put16(&zip, 0);
    zip += name;
    zip += data;
    Put32(&central, 0x02014b50UL);
    Put16(&central, (3 << 8) | 20);  // made by: Unix, 2.0 (the mode below is a Unix one)
    Put16(&central, 20);
    Put16(&central, 0);
    Put16(&central, 0);
    Put16(&central, kTime);
    Put16(&central, kDate);
    Put32(&central, crc);
    Put32(&central, data.size());
    Put32(&central, data.size());
    Put16(&central, static_cast<unsigned>(name.size()));
    Put16(&central, 0);  // extra
    Put16(&central, 0);  // comment
    Put16(&central, 0);  // disk
    Put16(&central, 0);  // internal attributes
    const unsigned long mode = name.ends_with(".so") ? 0100755 : 0100644;
    Put32(&central, mode << 16);
    Put32(&central, offset);
    central += name;
  }
  const unsigned long central_offset = zip.size();
  if (files.size() > 0xFFFF || central_offset + central.size() >= 0xFFFFFFFFUL)
    throw std::runtime_error("an FMU of more than 65535 entries or 4 GiB needs Zip64, which gearsim does not write");
  zip += central;
  Put32(&zip, 0x06054b50UL);
  Put16(&zip, 0);
  Put16(&zip, 0);
  Put16(&zip, static_cast<unsigned>(files.size()));
  Put16(&zip, static_cast<unsigned>(files.size()));
  Put32(&zip, central.size());
  Put32(&zip, central_offset);
  Put16(&zip, 0);
  return zip;
}

FmuResources CarriedResources(const Config& config) {
  FmuResources r;
  const std::string yaml = ToYaml(config);
  YAML::Node root = YAML::Load(yaml);
  RenameTables(root, "", &r);
  if (r.tables.empty()) {
    r.config_yaml = yaml;
  } else {
    YAML::Emitter e;
    e << root;
    r.config_yaml = std::string("# resolved by gearsim fmu: its tables are in resources/tables/\n") + e.c_str() + "\n";
  }
  return r;
}

std::string FmuModelDescription(const Config& config, const std::vector<FmuVariable>& variables) {
  std::ostringstream x;
  const double fs = config.sampling.rate_Hz;
  const std::string name = config.source.empty() || config.source == "-" ? std::string("gearsim")
                                                                           : fs::path(config.source).stem().string();
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"" << Xml(name) << "\" guid=\"" << FmuGuid(config)
    << "\"\n  description=\"gearsim: nonsmooth spur-gear contact vibration under variable speed; the input is held "
       "on the sampling grid (a communication step is a whole number of "
    << Num(1.0 / fs) << " s samples) and every contact event is located inside doStep\"\n"
    << "  generationTool=\"gearsim " << kVersion << "\" variableNamingConvention=\"flat\" "
    << "numberOfEventIndicators=\"0\">\n"
    << "  <CoSimulation modelIdentifier=\"" << kFmuModelIdentifier << "\" needsExecutionTool=\"false\" "
    << "canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" "
    << "canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" "
    << "canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\" "
    << "providesDirectionalDerivative=\"false\"/>\n";
  std::set<std::string> units;
  for (const auto& v : variables)
    if (!v.unit.empty()) units.insert(v.unit);
  // each unit with its SI base where it is one of these (an importer converts a kN input
  // against a port in N by it); FMI 2.0 section 2.2.2
  static const std::map<std::string, std::string> kBase = {
      {"um", "m=\"1\" factor=\"1e-06\""},           {"mm", "m=\"1\" factor=\"0.001\""},
      {"m", "m=\"1\""},                               {"s", "s=\"1\""},
      {"Hz", "s=\"-1\""},                             {"N", "kg=\"1\" m=\"1\" s=\"-2\""},
      {"kN", "kg=\"1\" m=\"1\" s=\"-2\" factor=\"1000\""}, {"N m", "kg=\"1\" m=\"2\" s=\"-2\""},
      {"kg", "kg=\"1\""},                             {"kg m2", "kg=\"1\" m=\"2\""},
      {"N/m", "kg=\"1\" s=\"-2\""},                   {"N s/m", "kg=\"1\" s=\"-1\""},
      {"rad", "rad=\"1\""},                           {"deg", "rad=\"1\" factor=\"0.017453292519943295\""},
      {"rpm", "rad=\"1\" s=\"-1\" factor=\"0.10471975511965977\""}};
  x << "  <UnitDefinitions>\n";
  for (const auto& u : units) {
    const auto b = kBase.find(u);
    if (b == kBase.end()) x << "    <Unit name=\"" << Xml(u) << "\"/>\n";
    else x << "    <Unit name=\"" << Xml(u) << "\"><BaseUnit " << b->second << "/></Unit>\n";
  }
  x << "  </UnitDefinitions>\n";
  x << "  <LogCategories>\n"
    << "    <Category name=\"logStatusError\" description=\"a call refused, with why\"/>\n"
    << "    <Category name=\"logAll\" description=\"everything logged\"/>\n"
    << "  </LogCategories>\n";
  x << "  <DefaultExperiment startTime=\"0\" stopTime=\"" << Num(config.task.horizon_s) << "\" stepSize=\""
    << Num(1.0 / fs) << "\"/>\n";
  x << "  <ModelVariables>\n";
  for (const auto& v : variables) {
    const char* type = v.type == FmuType::kReal ? "Real" : "Integer";
    x << "    <ScalarVariable name=\"" << Xml(v.name) << "\" valueReference=\"" << v.value_reference << "\"";
    if (!v.description.empty()) x << " description=\"" << Xml(v.description) << "\"";
    std::string attrs;
    switch (v.causality) {
      case FmuCausality::kParameter:
        x << " causality=\"parameter\" variability=\"fixed\" initial=\"exact\"";
        attrs = " start=\"" + Num(v.start) + "\"";
        break;
      case FmuCausality::kInput:
        x << " causality=\"input\" variability=\"" << (v.type == FmuType::kReal ? "continuous" : "discrete") << "\"";
        attrs = " start=\"" + Num(v.start) + "\"";
        break;
      case FmuCausality::kOutput:
        x << " causality=\"output\" variability=\"" << (v.type == FmuType::kReal ? "continuous" : "discrete")
          << "\" initial=\"calculated\"";
        break;
    }
    if (!v.unit.empty()) attrs += " unit=\"" + Xml(v.unit) + "\"";
    x << ">\n      <" << type << attrs << "/>\n    </ScalarVariable>\n";
  }
  x << "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
  // outputs depend on the inputs through the state only (no direct feed-through)
  for (const auto& v : variables)
    if (v.causality == FmuCausality::kOutput)
      x << "      <Unknown index=\"" << v.value_reference + 1 << "\" dependencies=\"\"/>\n";
  // at initialisation they depend on the parameters (no dependencies attribute: on all)
  x << "    </Outputs>\n    <InitialUnknowns>\n";
  for (const auto& v : variables)
    if (v.causality == FmuCausality::kOutput) x << "      <Unknown index=\"" << v.value_reference + 1 << "\"/>\n";
  x << "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
  return x.str();
}

void WriteFmu(const Config& config, const std::string& library_bytes, const std::string& path, bool force) {
  const fs::path out(path);
  std::error_code ec;
  const auto st = fs::symlink_status(out, ec);
  if (fs::exists(st)) {
    if (!fs::is_regular_file(st)) throw OutputRefused(path + ": is not a regular file (a folder, a link, a device)");
    if (!IsGearsimFmu(path) && !force)
      throw OutputRefused(path + ": exists and is not an FMU gearsim wrote (--force replaces it)");
  }
  const FmuResources res = CarriedResources(config);
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back("modelDescription.xml", FmuModelDescription(config, FmuVariables(config)));
  files.emplace_back(std::string("binaries/linux64/") + kFmuModelIdentifier + ".so", library_bytes);
  files.emplace_back("resources/config.yaml", res.config_yaml);
  for (const auto& t : res.tables) files.push_back(t);
  const std::string zip = ZipStored(files);
  // beside the path, fsynced, renamed over it, the folder fsynced
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  // a name of its own: created exclusively, never through a link or over a file there
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    tmp = (dir / ("." + out.filename().string() + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(attempt)))
              .string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && (errno != EEXIST || attempt >= 100))
      throw std::runtime_error(tmp + ": cannot create (" + std::strerror(errno) + ")");
  }
  std::size_t done = 0;
  while (done < zip.size()) {
    const ssize_t n = ::write(fd, zip.data() + done, zip.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error(tmp + ": cannot write (" + std::strerror(e) + ")");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(tmp + ": cannot write (" + std::strerror(e) + ")");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace (" + std::strerror(e) + ")");
  }
  SyncPath(dir.string());
}

}  // namespace gearilc::io
