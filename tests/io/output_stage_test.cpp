// Atomic staging: nothing appears before Commit, everything at Commit, and an abandoned
// stage leaves no file behind.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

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
  // an earlier run's output, from before the folder mark (its summary says whose it is)
  std::ofstream(d / "summary.json") << R"({"command": "run", "gearsim_version": "0.1.0"})" << "\n";
  {
    OutputStage s(d.string(), "run");
    s.WriteText("summary.json", "{}\n");
    std::ofstream(s.Path("cases/case_000001.json")) << "{}\n";
    CHECK(fs::file_size(d / "summary.json") > 3);  // still the earlier run's
    CHECK(fs::exists(d / "tradeoff.csv"));  // the old folder is untouched until the commit
    s.Commit();
  }
  CHECK(fs::exists(d / "summary.json"));
  CHECK(fs::exists(d / "cases/case_000001.json"));
  CHECK_FALSE(fs::exists(d / "tradeoff.csv"));  // no file of the earlier run survives
  CHECK(Count(parent) == 1);                    // no staging or old folder left beside it
  CHECK(gearilc::io::FolderKind(d.string()) == "run");
  fs::remove_all(parent);
}

TEST_CASE("an abandoned stage leaves nothing, not even the parent it made", "[io][stage]") {
  const fs::path parent = Fresh("abandon");
  {
    OutputStage s((parent / "run").string(), "run");
    s.WriteText("summary.json", "{}\n");
  }
  CHECK_FALSE(fs::exists(parent));
}

TEST_CASE("in place, files appear in staging order and the folder's other files stay", "[io][stage]") {
  const fs::path d = Fresh("inplace");
  fs::create_directories(d / "cases");
  std::ofstream(d / "cases" / "case_000000.json") << "{}\n";
  {
    OutputStage s(d.string(), "perturb", OutputStage::Mode::kInPlace);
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
  CHECK_THROWS_WITH(OutputStage("/proc/gearsim_cannot_write", "run"), Catch::Contains("/proc/gearsim_cannot_write"));
  const fs::path d = Fresh("link");
  fs::create_directories(d);
  fs::create_symlink(d / "nowhere", d / "dangling");
  CHECK_THROWS_WITH(OutputStage((d / "dangling").string(), "run"), Catch::Contains("dangling symbolic link"));
  fs::remove_all(d);
}

namespace {
// a pid that is certainly dead: a child that has exited and been reaped
long DeadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}
std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST_CASE("a folder of files gearsim did not write is refused untouched, or replaced with force", "[io][stage]") {
  const fs::path d = Fresh("foreign");
  fs::create_directories(d / "sub");
  std::ofstream(d / "thesis.tex") << "\\chapter{one}\n";
  std::ofstream(d / "sub" / "data.csv") << "1,2\n";
  for (auto mode : {OutputStage::Mode::kReplace, OutputStage::Mode::kInPlace}) {
    CHECK_THROWS_AS(OutputStage(d.string(), "run", mode), gearilc::io::OutputRefused);
    CHECK_THROWS_WITH(OutputStage(d.string(), "perturb", mode), Catch::Contains("thesis.tex") &&
                                                                    Catch::Contains("--force"));
    CHECK(Slurp(d / "thesis.tex") == "\\chapter{one}\n");
    CHECK(fs::exists(d / "sub" / "data.csv"));
    CHECK_FALSE(fs::exists(d / ".lock"));  // not even the lock was made
    CHECK(Count(d.parent_path() / d.filename()) == 2);
  }
  {
    OutputStage s(d.string(), "run", OutputStage::Mode::kReplace, /*force=*/true);
    s.WriteText("summary.json", "{}\n");
    s.Commit();
  }
  CHECK_FALSE(fs::exists(d / "thesis.tex"));
  CHECK(fs::exists(d / "summary.json"));
  fs::remove_all(d);
}

TEST_CASE("a folder of the same command with a user's file added is refused, naming the file", "[io][stage]") {
  const fs::path d = Fresh("added");
  {
    OutputStage s(d.string(), "run");
    s.WriteText("summary.json", "{}\n");
    std::ofstream(s.Path("figures/a.txt")) << "x\n";
    s.Commit();
  }
  CHECK(gearilc::io::FolderKind(d.string()) == "run");
  {
    OutputStage again(d.string(), "run");  // only files it wrote: replaced as before
    again.WriteText("summary.json", "{}\n");
    again.Commit();
  }
  std::ofstream(d / "notes.md") << "my notes\n";
  CHECK_THROWS_WITH(OutputStage(d.string(), "run"), Catch::Contains("notes.md"));
  CHECK(Slurp(d / "notes.md") == "my notes\n");
  fs::remove_all(d);
}

TEST_CASE("another command's folder is refused: run into a batch, perturb into a sweep", "[io][stage]") {
  const fs::path d = Fresh("kinds");
  {
    OutputStage s(d.string(), "sweep", OutputStage::Mode::kInPlace);
    s.WriteText("summary.json", "{}\n");
    s.Commit();
  }
  CHECK(gearilc::io::FolderKind(d.string()) == "sweep");
  CHECK_THROWS_WITH(OutputStage(d.string(), "perturb", OutputStage::Mode::kInPlace),
                    Catch::Contains("output of `gearsim sweep`"));
  CHECK_THROWS_WITH(OutputStage(d.string(), "run"), Catch::Contains("output of `gearsim sweep`"));
  CHECK(fs::exists(d / "summary.json"));
  // a journal from before the mark says whose folder it is too
  const fs::path legacy = Fresh("legacy");
  fs::create_directories(legacy / "cases");
  std::ofstream(legacy / "cases" / "case_000000.json") << "{}\n";
  CHECK(gearilc::io::FolderKind(legacy.string()) == "perturb");
  CHECK_THROWS_AS(OutputStage(legacy.string(), "sweep", OutputStage::Mode::kInPlace), gearilc::io::OutputRefused);
  fs::remove_all(d);
  fs::remove_all(legacy);
}

TEST_CASE("every command takes the folder lock: a second stage on a held folder is refused", "[io][stage]") {
  const fs::path d = Fresh("lock");
  OutputStage batch(d.string(), "perturb", OutputStage::Mode::kInPlace);
  // the same command (a second perturb), and a forced run that would swap the folder out
  CHECK_THROWS_WITH(OutputStage(d.string(), "perturb", OutputStage::Mode::kInPlace), Catch::Contains("in use"));
  CHECK_THROWS_WITH(OutputStage(d.string(), "run", OutputStage::Mode::kReplace, true), Catch::Contains("in use"));
  CHECK(fs::is_directory(d));
  fs::remove_all(d);
}

TEST_CASE("staging left by a dead gearsim is removed; a live one's and a user's look-alike stay", "[io][stage]") {
  const fs::path parent = Fresh("reap"), d = parent / "run";
  fs::create_directories(parent);
  const long dead = DeadPid();
  const fs::path stale = parent / (".run.tmp" + std::to_string(dead)), old = parent / (".run.old" + std::to_string(dead));
  const fs::path live = parent / ".run.tmp1";  // pid 1 runs
  const fs::path users = parent / (".run.tmp" + std::to_string(dead) + "x");
  for (const auto& p : {stale, old, live}) {
    fs::create_directories(p);
    std::ofstream(p / ".gearsim") << R"({"written_by": "gearsim", "command": "run", "files": []})" << "\n";
  }
  fs::create_directories(users);
  // in a batch folder: a journal entry and a trace cut by the kill
  const fs::path batch = parent / "batch";
  {
    OutputStage s(batch.string(), "perturb", OutputStage::Mode::kInPlace);
  }
  fs::create_directories(batch / "cases");
  const fs::path cut_entry = batch / "cases" / ("case_000003.json.tmp" + std::to_string(dead) + "_77");
  const fs::path cut_summary = batch / (".summary.json.tmp" + std::to_string(dead));
  std::ofstream(cut_entry) << "{\"bat";
  std::ofstream(cut_summary) << "{";
  {
    OutputStage s(d.string(), "run");
    OutputStage b(batch.string(), "perturb", OutputStage::Mode::kInPlace);
  }
  CHECK_FALSE(fs::exists(stale));
  CHECK_FALSE(fs::exists(old));
  CHECK(fs::exists(live));
  CHECK(fs::exists(users));
  CHECK_FALSE(fs::exists(cut_entry));
  CHECK_FALSE(fs::exists(cut_summary));
  fs::remove_all(parent);
}

TEST_CASE("the current folder, one that holds it, the root and a mount point are refused", "[io][stage]") {
  const fs::path d = Fresh("cwd");
  fs::create_directories(d / "inner");
  const fs::path was = fs::current_path();
  fs::current_path(d / "inner");
  CHECK_THROWS_WITH(OutputStage(".", "run"), Catch::Contains("current folder"));
  CHECK_THROWS_WITH(OutputStage("./", "perturb", OutputStage::Mode::kInPlace), Catch::Contains("current folder"));
  CHECK_THROWS_WITH(OutputStage("..", "run", OutputStage::Mode::kReplace, true), Catch::Contains("holds the current"));
  CHECK_THROWS_WITH(OutputStage(d.string(), "run", OutputStage::Mode::kReplace, true), Catch::Contains("holds the current"));
  fs::current_path(was);
  CHECK_THROWS_WITH(OutputStage("/", "run", OutputStage::Mode::kReplace, true), Catch::Contains("root"));
  CHECK_THROWS_WITH(OutputStage("/proc", "run", OutputStage::Mode::kReplace, true), Catch::Contains("mount point"));
  CHECK(fs::is_directory(d / "inner"));
  fs::remove_all(d);
}

TEST_CASE("an unmarked staging look-alike of a dead pid stays", "[io][stage]") {
  const fs::path parent = fs::temp_directory_path() / ("gearsim_probe_reap" + std::to_string(::getpid()));
  fs::remove_all(parent);
  fs::create_directories(parent);
  const fs::path users = parent / (".run.tmp" + std::to_string(DeadPid()));
  fs::create_directories(users);
  std::ofstream(users / "notes.txt") << "mine\n";
  {
    gearilc::io::OutputStage s((parent / "run").string(), "run");
  }
  CHECK(fs::exists(users / "notes.txt"));
  fs::remove_all(parent);
}
