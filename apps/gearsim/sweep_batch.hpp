#pragma once
// Shared by `sweep` and `sensitivity`: a sweep over a list of points (a grid, or a design's
// rows) run on the batch engine into an output folder's journal, resumable and sharded.

#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "gearilc/experiments/engine.hpp"
#include "gearilc/experiments/sweep.hpp"
#include "gearilc/io/output_stage.hpp"

namespace gearsim {

struct SweepBatchOptions {
  ConfigArgs config;
  int jobs = 0;  // 0: the usable cores
  std::string shard = "1/1";
  std::string out;
  bool force = false;
  std::string command = "sweep";  // the folder's kind and the summary's command
  std::string unit = "points";    // what the progress line counts
};

struct SweepBatch {
  gearilc::Config base;  // the first point's config: the header's and the journal key's
  std::unique_ptr<gearilc::io::OutputStage> stage;
  gearilc::EngineRun<gearilc::SweepItem> run;
  std::vector<gearilc::SweepPoint> points;
  int jobs = 1, shard_index = 1, shard_count = 1;
};

// a flag's bad value: exit 2, "FLAG TEXT: MSG"
[[noreturn]] void Bad(const std::string& flag, const std::string& text, const std::string& msg);
// a finite number, or Bad
double Number(const std::string& flag, const std::string& text, const std::string& s);
// KEY=... of a numeric config key ("stiffness.harmonics[1].phase_rad" included): its axis,
// the values still empty
gearilc::SweepAxis Axis(const std::string& flag, const std::string& text);

// the closing lines: how many points failed (noun: "points", "rows"; where: the file with the
// solver's reports; also: appended to the count's line), and exit 3 when every one did
void ReportFailedPoints(const std::vector<gearilc::SweepPoint>& points, const std::string& noun, const std::string& where,
                        const std::string& also = "");

// checks: the points (by index) whose configs are loaded before anything runs (a bad value
// is exit 2 at once, nothing written); then the folder is claimed and the items run
SweepBatch RunSweepBatch(const SweepBatchOptions& opt, const gearilc::SweepSpec& spec, const std::vector<long>& checks);

}  // namespace gearsim
