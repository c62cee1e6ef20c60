#pragma once
// A command's outputs appear together or not at all. In the default (replace) mode every
// file is written into a hidden temporary folder beside the output folder, each file and
// the folder are fsynced, and Commit() swaps the folder in for the old one, so no file of
// an earlier run survives and a kill leaves either the old folder or the new one. In the
// in-place mode (a perturb folder, whose journal must stay) the files are staged under
// hidden names in the folder itself and renamed in the order they were staged: the last
// one (summary.json) is the completion mark, removed first when a new run starts.
// Without Commit() the destructor removes what was staged. The folder is checked for being
// writable when the stage is made, before anything is simulated.

#include <string>
#include <utility>
#include <vector>

namespace gearilc::io {

class OutputStage {
 public:
  enum class Mode { kReplace, kInPlace };
  explicit OutputStage(std::string dir, Mode mode = Mode::kReplace);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;
  // the path to write final file name (relative to the folder, may name a subfolder) to now
  std::string Path(const std::string& name);
  void WriteText(const std::string& name, const std::string& text);
  void Commit();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, temp_dir_;
  Mode mode_;
  std::vector<std::pair<std::string, std::string>> staged_;  // temporary path, final path
  bool committed_ = false, made_parent_ = false;
};

// fsync a file or a folder; throws std::runtime_error naming the path
void SyncPath(const std::string& path);

}  // namespace gearilc::io
