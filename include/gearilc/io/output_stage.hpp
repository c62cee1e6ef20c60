#pragma once
// A command's outputs appear together or not at all, and never at the cost of a user's files.
//
// Claiming the folder (the constructor, before anything is simulated):
//   - refused (OutputRefused, exit 2): the current folder or one that holds it, `/`, a mount
//     point, a path that exists and is not a folder, a dangling symbolic link;
//   - a folder that holds anything is replaced (or resumed) only when it is the output of the
//     same command: its `.gearsim` mark names the command (older outputs: their summary.json
//     or journal does), and in replace mode every file in it is one that command wrote (the
//     mark lists them). Anything else is refused, naming what is there, unless `force`;
//   - the folder lock (DIR/.lock, flock) is taken for every command, so a run cannot swap a
//     folder out from under a running batch, nor two runs write one folder;
//   - staging left by a killed gearsim (`.NAME.tmpPID`, `.NAME.oldPID`, a journal's
//     `*.tmpPID_*`) whose pid is dead is removed; a live one's is left alone.
// In the default (replace) mode every file is written into a hidden temporary folder beside
// the output folder, each file and the folder are fsynced, and Commit() swaps the folder in
// for the old one, so no file of an earlier run survives and a kill leaves either the old
// folder or the new one. In the in-place mode (a batch folder, whose journal must stay) the
// files are staged under hidden names in the folder itself and renamed in the order they
// were staged: the last one (summary.json) is the completion mark, removed first when a new
// run starts (after the command has checked the journal is its own). Without Commit() the
// destructor removes what was staged; Ctrl-C or SIGTERM removes it too (InstallInterruptCleanup).

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace gearilc::io {

// an --out that may not be used (bad input: exit 2); nothing was touched
class OutputRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// one process per output folder: an advisory lock (DIR/.lock, holding the holder's pid),
// released when this object goes; a second process gets OutputRefused naming the holder
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// what a folder is: "" (absent, or empty but for a lock), the command whose output it is
// ("run", "perturb", ...), or "foreign" (files no gearsim wrote)
std::string FolderKind(const std::string& dir);

class OutputStage {
 public:
  enum class Mode { kReplace, kInPlace };
  // command: the kind of folder this stage writes ("run", "perturb", "sweep", ...);
  // force: use a folder that holds other files, or another command's output (replacing it)
  OutputStage(std::string dir, std::string command, Mode mode = Mode::kReplace, bool force = false);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;
  // the path to write final file name (relative to the folder, may name a subfolder) to now
  std::string Path(const std::string& name);
  void WriteText(const std::string& name, const std::string& text);
  // in-place mode: empty the folder but for its lock and mark (--force on another batch's folder)
  void Clear();
  void Commit();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, temp_dir_, command_;
  Mode mode_;
  std::vector<std::pair<std::string, std::string>> staged_;  // temporary path, final path
  std::vector<std::string> names_;                          // the final names, for the mark
  bool committed_ = false, made_parent_ = false, made_dir_ = false;
  std::unique_ptr<FolderLock> lock_;
};

// fsync a file or a folder; throws std::runtime_error naming the path
void SyncPath(const std::string& path);

// Ctrl-C, SIGTERM and SIGHUP remove the staging of every live OutputStage, then end the
// process with 128 + the signal. Call once in main, before any thread starts.
void InstallInterruptCleanup();

// remove a dead gearsim's staging in a folder: entries `.X.tmpPID`, `.X.oldPID` and
// `X.tmpPID_N` whose pid is not a running process (recursively into cases/, items/, traces/)
void ReapStaleStaging(const std::string& folder, bool recurse);

}  // namespace gearilc::io
