#pragma once
// Shared by the subcommands: exit codes, config loading with the one-line error, and the
// human-readable tables on stdout.

#include <CLI/CLI.hpp>

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/io/summary_json.hpp"

namespace gearsim {

// exit codes: 0 done, 2 bad input, 3 solver failure, 4 other runtime error
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitSolver = 3;
inline constexpr int kExitRuntime = 4;

// the error the user sees when a command ends early; carries its exit code
struct CommandError {
  int code;
  std::string message;
};

// the config every subcommand reads: a path ("-": standard input) and --set overrides
struct ConfigArgs {
  std::string path;
  std::vector<std::string> sets;  // key.path=value, applied in order
  bool strict = false;            // --strict: a plausibility warning is an error (exit 2)
};
// how a command's header names its config
inline std::string ConfigLabel(const ConfigArgs& args) { return args.path.empty() ? "(built-in nominal)" : args.path; }
// the positional CONFIG (optional: the built-in nominal case) and the repeatable --set
void AddConfigOptions(CLI::App* cmd, ConfigArgs* args);

// load a config with its overrides (extra: the subcommand's own flags, as key=value, after
// the --set ones); a bad one becomes a CommandError with exit code 2 before anything runs.
// Then the derived quantities on stdout (print_derived: not where stdout is the config
// itself) and the plausibility warnings on stderr, errors under --strict
gearilc::Config LoadOrFail(const ConfigArgs& args, const std::vector<std::string>& extra = {},
                           bool print_derived = true);

// the command line, for the summary header
void SetArgv(int argc, char** argv);
gearilc::io::Invocation Invoked(const std::string& command);

// one row per trial: the window metrics, and the convergence verdict when checked
void PrintMetricsTable(const std::vector<const gearilc::TrialOutcome*>& trials, const char* first = "trial");
// a drivetrain of several meshes: each row's figures per mesh (nothing for one mesh)
void PrintMeshTable(const std::vector<std::pair<std::string, const gearilc::TrialMetrics*>>& rows, const char* first);

// progress on stderr: a bar on a terminal, a line every tenth (or 10 s) otherwise
class Progress {
 public:
  // command: the line's prefix; unit: what is counted ("cases", "points")
  Progress(std::string command, std::string unit)
      : command_(std::move(command)), unit_(std::move(unit)), tty_(::isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}
  void operator()(long done, long total, long resumed) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const long fresh = done - resumed;
    const double rate = el > 0 ? fresh / el : 0.0;
    char left[32] = "? s left";  // no estimate before the first fresh case
    if (rate > 0) std::snprintf(left, sizeof left, "%.0f s left", (total - done) / rate);
    if (tty_) {
      const int width = 30;
      const int fill = total ? static_cast<int>(width * done / total) : width;
      std::fprintf(stderr, "\r[%.*s%*s] %ld/%ld %s  %.2f %s/s  %s ", fill, "==============================",
                   width - fill, "", done, total, unit_.c_str(), rate, unit_.c_str(), left);
      if (done == total) std::fputc('\n', stderr);
    } else if (first_ || done == total || done - last_ >= std::max(1L, total / 10) || el - last_t_ >= 10.0) {
      first_ = false;  // the first at once: a long batch is not silent until its first tenth
      std::fprintf(stderr, "%s: %ld/%ld %s (%ld resumed), %.2f %s/s, %s\n", command_.c_str(), done, total,
                   unit_.c_str(), resumed, rate, unit_.c_str(), left);
      last_ = done;
      last_t_ = el;
    }
    std::fflush(stderr);
  }

 private:
  std::string command_, unit_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  long last_ = 0;
  double last_t_ = 0;
  bool first_ = true;
};

// the cores this process may run on (its affinity mask: a Slurm task or taskset limit)
inline int UsableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// a whole number >= 0, with a short message (CLI11's NonNegativeNumber prints DBL_MAX in full)
inline CLI::Validator WholeNonNegative() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        char* end = nullptr;
        const long long x = std::strtoll(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0') return "expected a whole number, got '" + v + "'";
        if (x < 0) return "must be >= 0, got " + v;
        return {};
      },
      "INT >= 0");
}

// --shard i/n, 1 <= i <= n, or a CommandError (exit 2)
inline std::pair<int, int> ParseShard(const std::string& text) {
  int i = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n)
    throw CommandError{kExitBadInput, "--shard: expected i/n with 1 <= i <= n, got '" + text + "'"};
  return {i, n};
}

// the commands whose rows or cases are judged against one task refuse a varied task
// (gearilc::CheckOneTask, which their experiments apply too) before they claim --out: exit 2
inline void RefuseVariation(const gearilc::Config& cfg, const std::string& command) {
  if (const auto bad = gearilc::CheckOneTask(cfg, command))
    throw CommandError{kExitBadInput, command + ": " + bad->key + ": " + bad->message};
}

// --force: an --out that holds other files, or another command's output, is replaced
inline void AddForceFlag(CLI::App* cmd, bool* force) {
  cmd->add_flag("--force", *force,
                "use an --out that holds files gearsim did not write, or another command's (or batch's) output: "
                "its contents are replaced");
}

// the batch commands' --jobs, --shard and --out (resumable); shard_help: what a shard runs,
// e.g. "cases with case % n == i - 1"
inline void AddBatchFlags(CLI::App* cmd, int* jobs, std::string* shard, std::string* out, const std::string& shard_help) {
  cmd->add_option("--jobs,-j", *jobs, "worker threads, at most 1024 (0 or omitted: the cores this process may use)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--shard", *shard, "run only shard i of n (" + shard_help + ")")->capture_default_str();
  cmd->add_option("--out", *out, "output folder (re-running into it resumes)")->capture_default_str();
}

// subcommand registration, one per file
void SetupRun(CLI::App& app);
void SetupAblate(CLI::App& app);
void SetupPerturb(CLI::App& app);
void SetupMerge(CLI::App& app);
void SetupCompare(CLI::App& app);
void SetupModes(CLI::App& app);
void SetupSweep(CLI::App& app);
void SetupSensitivity(CLI::App& app);
void SetupRig(CLI::App& app);
void SetupFmu(CLI::App& app);
void SetupCalibrate(CLI::App& app);
void SetupKeys(CLI::App& app);
void SetupConfig(CLI::App& app);

}  // namespace gearsim
