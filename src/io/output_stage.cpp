#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "gearilc/io/output_stage.hpp"

namespace gearilc::io {

namespace fs = std::filesystem;

OutputStage::OutputStage(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir_ + ": " + ec.message());
}

OutputStage::~OutputStage() {
  if (committed_) return;
  std::error_code ec;
  for (const auto& [tmp, final_name] : staged_) fs::remove(tmp, ec);
}

std::string OutputStage::Path(const std::string& name) {
  // the temporary sits beside its final file (same folder, so rename is atomic), hidden
  const fs::path final_path = fs::path(dir_) / name;
  std::string hidden = ".";
  hidden += final_path.filename().string();
  hidden += ".tmp";
  hidden += std::to_string(::getpid());
  const std::string tmp = (final_path.parent_path() / hidden).string();
  staged_.emplace_back(tmp, final_path.string());
  return tmp;
}

void OutputStage::WriteText(const std::string& name, const std::string& text) {
  const std::string p = Path(name);
  std::ofstream out(p, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + p);
}

void OutputStage::Commit() {
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    fs::rename(tmp, final_path, ec);
    if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + final_path + ": " + ec.message());
  }
  committed_ = true;
}

}  // namespace gearilc::io
