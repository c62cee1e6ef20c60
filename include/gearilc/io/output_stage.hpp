#pragma once
// Atomic staging: a command's files are written under temporary names in the output folder
// and renamed together by Commit(); without Commit() the destructor removes them, so an
// interrupted or failed command never leaves a half-written file behind.

#include <string>
#include <utility>
#include <vector>

namespace gearilc::io {

class OutputStage {
 public:
  explicit OutputStage(std::string dir);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;
  // temporary path for final file name (relative to the folder)
  std::string Path(const std::string& name);
  void WriteText(const std::string& name, const std::string& text);
  void Commit();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> staged_;  // temp, final
  bool committed_ = false;
};

}  // namespace gearilc::io
