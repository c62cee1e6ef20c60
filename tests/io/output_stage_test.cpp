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

TEST_CASE("staged files appear together at Commit, under their final names", "[io][stage]") {
  const fs::path d = Fresh("commit");
  {
    OutputStage s(d.string());
    s.WriteText("summary.json", "{}\n");
    std::ofstream(s.Path("trace.csv")) << "t_s\n";
    CHECK_FALSE(fs::exists(d / "summary.json"));
    CHECK(Count(d) == 2);  // the two hidden temporaries
    s.Commit();
  }
  CHECK(fs::exists(d / "summary.json"));
  CHECK(fs::exists(d / "trace.csv"));
  CHECK(Count(d) == 2);
  fs::remove_all(d);
}

TEST_CASE("an abandoned stage removes its temporaries", "[io][stage]") {
  const fs::path d = Fresh("abandon");
  {
    OutputStage s(d.string());
    s.WriteText("summary.json", "{}\n");
  }
  CHECK(Count(d) == 0);
  fs::remove_all(d);
}
