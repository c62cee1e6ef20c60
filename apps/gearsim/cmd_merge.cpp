// gearsim merge DIR... : combine the outputs of perturb, sweep or sensitivity shards into the whole batch

#include <filesystem>

#include "common.hpp"
#include "gearilc/io/batch_folder.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/io/sensitivity_folder.hpp"
#include "gearilc/io/sweep_folder.hpp"

namespace gearsim {

namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out = "out/perturb";
  bool force = false;
};

void Merge(const MergeOptions& opt) {
  using namespace gearilc;
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& d : opt.dirs)
    if (fs::exists(opt.out) && fs::equivalent(d, opt.out, ec))
      throw CommandError{kExitBadInput, "--out " + opt.out + " is one of the folders being merged"};
  if (!opt.dirs.empty() && io::IsSweepFolder(opt.dirs.front())) {
    io::MergedSweep m;
    try {
      m = io::MergeSweepFolders(opt.dirs, Invoked("merge"));
    } catch (const BatchMismatch& e) {
      throw CommandError{kExitBadInput, e.what()};
    }
    // a complete sweep folder: journal, sweep.csv, summary.json; a sensitivity study's has
    // samples.csv and its indices instead of sweep.csv
    const std::string command = m.summary.value("command", std::string("sweep"));
    const bool study = command == "sensitivity";
    io::OutputStage stage(opt.out, command, io::OutputStage::Mode::kReplace, opt.force);
    std::size_t points = 0;
    for (const auto& item : m.items) {
      char name[40];
      std::snprintf(name, sizeof name, "items/item_%06ld.json", item.index);
      stage.WriteText(name, io::Json{{"batch", m.key}, {"record", io::SweepItemToJson(item)}}.dump(1) + "\n");
      points += item.points.size();
    }
    if (study) {
      const SweepSpec spec = io::SweepSpecFromJson(m.summary.at("sweep"));
      const auto all = io::PointsOf(m.items);
      const auto indices = AnalyzeSweep(spec, all);
      m.summary["sensitivity"] = io::SensitivityJson(*spec.design, indices);
      stage.WriteText("samples.csv", io::SamplesCsv(spec, all));
      stage.WriteText("indices.csv", io::IndicesCsv(*spec.design, indices));
    } else {
      stage.WriteText("sweep.csv", m.csv);
    }
    stage.WriteText("summary.json", m.summary.dump(2) + "\n");
    stage.Commit();
    std::printf("gearsim merge: %zu %s from %zu folders -> %s%s\n", points, study ? "sensitivity rows" : "sweep points",
                opt.dirs.size(), opt.out.c_str(), study ? "/indices.csv" : "");
    return;
  }
  io::MergedBatch m;
  try {
    m = io::MergeFolders(opt.dirs, Invoked("merge"));
  } catch (const BatchMismatch& e) {
    throw CommandError{kExitBadInput, e.what()};
  }
  // the merged folder is a complete batch folder: journal, cases.csv, summary.json
  io::OutputStage stage(opt.out, "perturb", io::OutputStage::Mode::kReplace, opt.force);
  for (const auto& r : m.records) {
    char name[40];
    std::snprintf(name, sizeof name, "cases/case_%06ld.json", r.index);
    stage.WriteText(name, io::JournalEntry(m.key, r));
  }
  stage.WriteText("cases.csv", io::CasesCsv(m.records));
  stage.WriteText("summary.json", m.summary.dump(2) + "\n");
  stage.Commit();
  std::printf("gearsim merge: %zu cases from %zu folders -> %s\n", m.records.size(), opt.dirs.size(),
              opt.out.c_str());
}

}  // namespace

void SetupMerge(CLI::App& app) {
  auto opt = std::make_shared<MergeOptions>();
  auto* cmd = app.add_subcommand("merge", "Combine perturb, sweep or sensitivity shard folders into the folder of the whole batch");
  cmd->add_option("dirs", opt->dirs, "shard output folders")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", opt->out, "output folder (absent, empty, or an earlier merge's)")->capture_default_str();
  AddForceFlag(cmd, &opt->force);
  cmd->callback([opt]() { Merge(*opt); });
}

}  // namespace gearsim
