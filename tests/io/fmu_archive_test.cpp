// The FMU archive (io/fmu_archive.hpp): zip's CRC-32 check value, a stored zip whose records
// point where they must, a model description that lists every variable once with its value
// reference and each output in ModelStructure, a carried config that loads back to the same
// config hash (so the library's GUID check passes) with its tables inside, and a write that
// never replaces a file gearsim did not write.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gearilc/io/fmu_archive.hpp"
#include "gearilc/io/output_stage.hpp"
#include "test_support.hpp"

using namespace gearilc;
namespace fs = std::filesystem;

namespace {

unsigned long U32(const std::string& s, std::size_t at) {
  unsigned long v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}
unsigned U16(const std::string& s, std::size_t at) {
  return static_cast<unsigned>(static_cast<unsigned char>(s[at])) |
         (static_cast<unsigned>(static_cast<unsigned char>(s[at + 1])) << 8);
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t Occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("CRC-32 is zip's", "[fmu_archive]") {
  CHECK(io::Crc32("123456789") == 0xCBF43926UL);  // the standard check value
  CHECK(io::Crc32("") == 0UL);
}

TEST_CASE("a stored zip's records", "[fmu_archive]") {
  const std::string zip = io::ZipStored({{"a.txt", "hello"}, {"dir/b.bin", std::string("\0\1\2", 3)}});
  CHECK(U32(zip, 0) == 0x04034b50UL);
  CHECK(U32(zip, 14) == io::Crc32("hello"));
  CHECK(U32(zip, 18) == 5);
  CHECK(zip.substr(30, 5) == "a.txt");
  CHECK(zip.substr(35, 5) == "hello");
  const std::size_t eocd = zip.size() - 22;
  REQUIRE(U32(zip, eocd) == 0x06054b50UL);
  CHECK(U16(zip, eocd + 10) == 2);
  const std::size_t central = U32(zip, eocd + 16);
  CHECK(U32(zip, central) == 0x02014b50UL);
  CHECK(U32(zip, eocd + 12) == eocd - central);
  const std::size_t second = central + 46 + 5;
  REQUIRE(U32(zip, second) == 0x02014b50UL);
  CHECK(U32(zip, second + 42) == 30 + 5 + 5);  // the second local header's offset
  CHECK(zip.substr(second + 46, 9) == "dir/b.bin");
}

TEST_CASE("the model description lists every variable once", "[fmu_archive]") {
  const Config c = testing::Nominal();
  const auto vars = FmuVariables(c);
  const std::string xml = io::FmuModelDescription(c, vars);
  CHECK(xml.find("guid=\"" + io::FmuGuid(c) + "\"") != std::string::npos);
  CHECK(xml.find("<CoSimulation modelIdentifier=\"gearsim\"") != std::string::npos);
  CHECK(xml.find("stepSize=\"0.0001\"") != std::string::npos);
  CHECK(Occurrences(xml, "<ScalarVariable ") == vars.size());
  for (const auto& v : vars) {
    INFO(v.name);
    CHECK(Occurrences(xml, "name=\"" + v.name + "\" valueReference=\"" + std::to_string(v.value_reference) + "\"") == 1);
    if (v.causality == FmuCausality::kOutput)
      CHECK(Occurrences(xml, "<Unknown index=\"" + std::to_string(v.value_reference + 1) + "\"") == 2);
  }
  // at initialisation the outputs depend on the parameters: no empty dependency list there
  CHECK(Occurrences(xml, "dependencies=\"\"") == Occurrences(xml, "causality=\"output\""));
  CHECK(xml.find("<Unit name=\"um\"><BaseUnit m=\"1\" factor=\"1e-06\"/></Unit>") != std::string::npos);
  CHECK(xml.find("<Unit name=\"kN\"><BaseUnit kg=\"1\" m=\"1\" s=\"-2\" factor=\"1000\"/></Unit>") != std::string::npos);
}

TEST_CASE("the carried config is the config, its tables inside", "[fmu_archive]") {
  const Config c = LoadConfig(testing::SourcePath("configs/examples/stiffness_table.yaml"));
  const io::FmuResources r = io::CarriedResources(c);
  REQUIRE(r.tables.size() == 1);
  CHECK(r.tables[0].first == "resources/tables/0_stiffness_tca.csv");
  CHECK(r.tables[0].second == testing::ReadSource("configs/examples/data/stiffness_tca.csv"));
  // unpacked as an importer unpacks it, it loads to the same config hash: the GUID holds
  const fs::path dir = fs::temp_directory_path() / ("fmu_archive_test_" + std::to_string(::getpid()));
  fs::create_directories(dir / "resources" / "tables");
  std::ofstream(dir / "resources" / "config.yaml") << r.config_yaml;
  std::ofstream(dir / r.tables[0].first, std::ios::binary) << r.tables[0].second;
  const Config back = LoadConfig((dir / "resources" / "config.yaml").string());
  CHECK(ConfigHash(back) == ConfigHash(c));
  CHECK(io::FmuGuid(back) == io::FmuGuid(c));
  // the nominal case carries its resolved YAML as it is
  CHECK(io::CarriedResources(testing::Nominal()).config_yaml == ToYaml(testing::Nominal()));
  fs::remove_all(dir);
}

TEST_CASE("writing an FMU never replaces a file gearsim did not write", "[fmu_archive]") {
  const fs::path dir = fs::temp_directory_path() / ("fmu_write_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Config c = testing::Nominal();
  const fs::path fmu = dir / "plant.fmu";
  io::WriteFmu(c, "ELF-bytes", fmu.string(), false);
  const std::string first = Slurp(fmu);
  CHECK(first.rfind("PK", 0) == 0);
  io::WriteFmu(c, "ELF-bytes", fmu.string(), false);  // its own: replaced, the same bytes
  CHECK(Slurp(fmu) == first);
  std::ofstream(dir / "notes.fmu") << "a user's file";
  CHECK_THROWS_AS(io::WriteFmu(c, "ELF-bytes", (dir / "notes.fmu").string(), false), io::OutputRefused);
  CHECK(Slurp(dir / "notes.fmu") == "a user's file");
  io::WriteFmu(c, "ELF-bytes", (dir / "notes.fmu").string(), true);  // --force
  CHECK(Slurp(dir / "notes.fmu") == first);
  // a zip that is not gearsim's FMU, and another tool's FMU: refused, kept
  const std::string other = io::ZipStored({{"readme.txt", "generationTool=\"gearsim 0.2\""}});
  std::ofstream(dir / "other.zip", std::ios::binary) << other;
  CHECK_THROWS_AS(io::WriteFmu(c, "ELF-bytes", (dir / "other.zip").string(), false), io::OutputRefused);
  const std::string foreign =
      io::ZipStored({{"modelDescription.xml", "<fmiModelDescription generationTool=\"Dymola\"/>"}});
  std::ofstream(dir / "dymola.fmu", std::ios::binary) << foreign;
  CHECK_THROWS_AS(io::WriteFmu(c, "ELF-bytes", (dir / "dymola.fmu").string(), false), io::OutputRefused);
  CHECK(Slurp(dir / "dymola.fmu") == foreign);
  fs::remove(dir / "other.zip");
  fs::remove(dir / "dymola.fmu");
  CHECK_THROWS_AS(io::WriteFmu(c, "ELF-bytes", dir.string(), true), io::OutputRefused);  // a folder
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.is_regular_file();
  CHECK(entries == 2);  // no staging left behind
  CHECK_THROWS_AS(io::WriteFmu(c, "x", (dir / "no" / "such" / "plant.fmu").string(), false), std::runtime_error);
  fs::remove_all(dir);
}
