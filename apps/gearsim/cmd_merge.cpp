// gearsim merge DIR... : combine the outputs of perturb shards into the whole batch

#include <filesystem>
#include <fstream>
#include <map>

#include "common.hpp"
#include "gearilc/batch.hpp"
#include "gearilc/io.hpp"

namespace gearsim {

namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out = "out/perturb";
};

gearilc::io::Json ReadSummary(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / "summary.json").string();
  std::ifstream in(path);
  if (!in) throw CommandError{kExitBadInput, path + ": no summary.json (is this a perturb output folder?)"};
  return gearilc::io::Json::parse(in);
}

void Merge(const MergeOptions& opt) {
  using namespace gearilc;
  // every shard must belong to the same batch: same config, seed and size
  io::Json base = ReadSummary(opt.dirs.front());
  const std::string key = base["config_hash"].get<std::string>() + "-seed-" +
                          std::to_string(base["seed"].get<std::uint64_t>());
  std::map<long, CaseRecord> all;
  for (const auto& dir : opt.dirs) {
    const io::Json s = ReadSummary(dir);
    for (const char* k : {"config_hash", "seed", "cases_requested", "learning_trials", "config_source"})
      if (s[k] != base[k])
        throw CommandError{kExitBadInput, dir + ": " + k + " differs from " + opt.dirs.front() + " (another batch)"};
    std::vector<CaseRecord> recs;
    try {
      recs = ReadJournal(dir, key);
    } catch (const std::exception& e) {
      throw CommandError{kExitBadInput, e.what()};
    }
    for (auto& r : recs) {
      auto [it, fresh] = all.emplace(r.index, r);
      if (!fresh && CaseToJson(it->second).dump() != CaseToJson(r).dump())
        throw CommandError{kExitBadInput, dir + ": case " + std::to_string(r.index) + " differs between shards"};
    }
  }
  const long n = base["cases_requested"].get<long>();
  std::vector<CaseRecord> records;
  std::string missing;
  for (long i = 0; i < n; ++i) {
    auto it = all.find(i);
    if (it == all.end()) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    else records.push_back(it->second);
  }
  if (!missing.empty()) throw CommandError{kExitBadInput, "merge: cases missing from the shards: " + missing};
  // the whole-run summary: the shards' header without the shard, statistics over every case
  base.erase("shard");
  base["statistics"] = BatchStatistics(records, base["learning_trials"].get<int>());
  io::OutputStage stage(opt.out);
  std::filesystem::create_directories(std::filesystem::path(opt.out) / "cases");
  for (const auto& r : records) {
    char name[40];
    std::snprintf(name, sizeof name, "cases/case_%06ld.json", r.index);
    stage.WriteText(name, io::Json{{"batch", key}, {"record", CaseToJson(r)}}.dump(1) + "\n");
  }
  stage.WriteText("cases.csv", CasesCsv(records));
  stage.WriteText("summary.json", base.dump(2) + "\n");
  stage.Commit();
  std::printf("gearsim merge: %zu cases from %zu folders -> %s\n", records.size(), opt.dirs.size(), opt.out.c_str());
}

}  // namespace

void SetupMerge(CLI::App& app, int* /*exit_code*/) {
  auto opt = std::make_shared<MergeOptions>();
  auto* cmd = app.add_subcommand("merge", "Combine perturb shard folders into the summary of the whole batch");
  cmd->add_option("dirs", opt->dirs, "shard output folders")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  cmd->callback([opt]() { Merge(*opt); });
}

}  // namespace gearsim
