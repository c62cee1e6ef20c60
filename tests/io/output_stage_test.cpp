// Atomic staging: nothing appears before Commit, everything at Commit, and an abandoned
// stage leaves no file behind.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "gearilc/io/output_stage.hpp"

namespace fs = std::filesystem;
using gearilc::io::OutputStage;

namespace {
fs::path Fresh(const char* name) {
  const fs::path p = fs::temp_directory_path() / (std::string("gearsim_stage_") + name + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}
std::size_t Count(const fs::path& d) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(d), fs::directory_iterator{}));
}
}  // namespace

TEST_CASE("staged files appear together at Commit, and replace the old folder whole", "[io][stage]") {
  const fs::path parent = Fresh("commit"), d = parent / "run";
  fs::create_directories(d);
  std::ofstream(d / "tradeoff.csv") << "an earlier run's file\n";
  {
    OutputStage s(d.string());
    s.WriteText("summary.json", "{}\n");
    std::ofstream(s.Path("cases/case_000001.json")) << "{}\n";
    CHECK_FALSE(fs::exists(d / "summary.json"));
    CHECK(fs::exists(d / "tradeoff.csv"));  // the old folder is untouched until the commit
    s.Commit();
  }
  CHECK(fs::exists(d / "summary.json"));
  CHECK(fs::exists(d / "cases/case_000001.json"));
  CHECK_FALSE(fs::exists(d / "tradeoff.csv"));  // no file of the earlier run survives
  CHECK(Count(parent) == 1);                    // no staging or old folder left beside it
  fs::remove_all(parent);
}

TEST_CASE("an abandoned stage leaves nothing, not even the parent it made", "[io][stage]") {
  const fs::path parent = Fresh("abandon");
  {
    OutputStage s((parent / "run").string());
    s.WriteText("summary.json", "{}\n");
  }
  CHECK_FALSE(fs::exists(parent));
}

TEST_CASE("in place, files appear in staging order and the folder's other files stay", "[io][stage]") {
  const fs::path d = Fresh("inplace");
  fs::create_directories(d / "cases");
  std::ofstream(d / "cases" / "case_000000.json") << "{}\n";
  {
    OutputStage s(d.string(), OutputStage::Mode::kInPlace);
    s.WriteText("cases.csv", "case\n");
    s.WriteText("summary.json", "{}\n");
    CHECK_FALSE(fs::exists(d / "summary.json"));
    s.Commit();
  }
  CHECK(fs::exists(d / "summary.json"));
  CHECK(fs::exists(d / "cases" / "case_000000.json"));
  CHECK(fs::last_write_time(d / "summary.json") >= fs::last_write_time(d / "cases.csv"));
  fs::remove_all(d);
}

TEST_CASE("a folder that cannot be written fails when the stage is made", "[io][stage]") {
  CHECK_THROWS_WITH(OutputStage("/proc/gearsim_cannot_write"), Catch::Contains("/proc/gearsim_cannot_write"));
  const fs::path d = Fresh("link");
  fs::create_directories(d);
  fs::create_symlink(d / "nowhere", d / "dangling");
  CHECK_THROWS_WITH(OutputStage((d / "dangling").string()), Catch::Contains("dangling symbolic link"));
  fs::remove_all(d);
}
