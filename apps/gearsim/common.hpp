#pragma once
// Shared by the subcommands: exit codes, config loading with the one-line error, and the
// human-readable tables on stdout.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "gearilc/config/config.hpp"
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
};
// how a command's header names its config
inline std::string ConfigLabel(const ConfigArgs& args) { return args.path.empty() ? "(built-in nominal)" : args.path; }
// the positional CONFIG (optional: the built-in nominal case) and the repeatable --set
void AddConfigOptions(CLI::App* cmd, ConfigArgs* args);

// load a config with its overrides (extra: the subcommand's own flags, as key=value, after
// the --set ones); a bad one becomes a CommandError with exit code 2 before anything runs
gearilc::Config LoadOrFail(const ConfigArgs& args, const std::vector<std::string>& extra = {});

// the command line, for the summary header
void SetArgv(int argc, char** argv);
gearilc::io::Invocation Invoked(const std::string& command);

// one row per trial: the window metrics, and the convergence verdict when checked
void PrintMetricsTable(const std::vector<const gearilc::TrialOutcome*>& trials);

// subcommand registration, one per file
void SetupRun(CLI::App& app);
void SetupAblate(CLI::App& app);
void SetupPerturb(CLI::App& app);
void SetupMerge(CLI::App& app);
void SetupCompare(CLI::App& app);
void SetupKeys(CLI::App& app);
void SetupConfig(CLI::App& app);

}  // namespace gearsim
