#include "gearilc/experiments/batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "gearilc/version.hpp"

namespace gearilc {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::vector<long> ShardCases(long cases, int shard_index, int shard_count) {
  std::vector<long> out;
  for (long i = shard_index - 1; i < cases; i += shard_count) out.push_back(i);
  return out;
}

std::string BatchKey(const Config& config, std::uint64_t seed) {
  return ConfigHash(config) + "-seed-" + std::to_string(seed);
}

namespace {

std::string CasePath(const std::string& dir, long index) {
  char name[32];
  std::snprintf(name, sizeof name, "case_%06ld.json", index);
  return (fs::path(dir) / "cases" / name).string();
}

// write a file whole or not at all
void WriteAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid()) + "_" +
                          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

Json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return Json::parse(in);
}

}  // namespace

std::vector<CaseRecord> ReadJournal(const std::string& dir, const std::string& expected_key) {
  std::vector<CaseRecord> out;
  const fs::path cases = fs::path(dir) / "cases";
  if (!fs::exists(cases)) return out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cases)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("case_", 0) == 0 && e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const Json j = ReadJson(f.string());
    if (j.at("batch").get<std::string>() != expected_key)
      throw BatchMismatch(f.string() + " belongs to another batch (" + j.at("batch").get<std::string>() +
                               ", expected " + expected_key + "): use a fresh output folder");
    out.push_back(CaseFromJson(j.at("record")));
  }
  return out;
}

BatchResult RunBatch(const Config& config, const BatchOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::string key = BatchKey(config, o.seed);
  fs::create_directories(fs::path(o.out) / "cases");
  const std::vector<long> mine = ShardCases(o.cases, o.shard_index, o.shard_count);

  // resume: every journaled case of this batch is taken as finished
  std::map<long, CaseRecord> done;
  for (auto& r : ReadJournal(o.out, key)) done.emplace(r.index, std::move(r));
  std::vector<long> todo;
  BatchResult result;
  for (long i : mine) {
    if (done.count(i)) ++result.resumed;
    else todo.push_back(i);
  }

  // workers take the next case from a shared counter; each result is journaled at once
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  long finished = result.resumed;
  const long total = static_cast<long>(mine.size());
  if (o.on_progress) o.on_progress(finished, total, result.resumed);
  std::exception_ptr error;
  auto worker = [&]() {
    while (true) {
      const std::size_t slot = next.fetch_add(1);
      if (slot >= todo.size()) return;
      try {
        const CaseRecord r = RunCase(config, o.seed, todo[slot]);
        WriteAtomic(CasePath(o.out, r.index), JournalEntry(key, r));
        std::lock_guard<std::mutex> lock(mu);
        ++finished;
        if (o.on_progress) o.on_progress(finished, total, result.resumed);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = todo.size();  // stop handing out cases
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(1, todo.size()))));
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  // every record comes back through the journal: resumed and fresh cases are read alike
  std::map<long, CaseRecord> all;
  for (auto& r : ReadJournal(o.out, key)) all.emplace(r.index, std::move(r));
  for (long i : mine) {
    auto it = all.find(i);
    if (it == all.end()) throw std::runtime_error("case " + std::to_string(i) + " missing from the journal");
    result.records.push_back(it->second);
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string JournalEntry(const std::string& key, const CaseRecord& r) {
  return Json{{"batch", key}, {"record", CaseToJson(r)}}.dump(1) + "\n";
}

MergedBatch MergeFolders(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw BatchMismatch("merge: no folders given");
  auto summary_of = [](const std::string& dir) {
    const std::string path = (fs::path(dir) / "summary.json").string();
    if (!fs::exists(path)) throw BatchMismatch(path + ": no summary.json (is this a perturb output folder?)");
    return ReadJson(path);
  };
  MergedBatch m;
  m.summary = summary_of(dirs.front());
  m.key = m.summary.at("config_hash").get<std::string>() + "-seed-" +
          std::to_string(m.summary.at("seed").get<std::uint64_t>());
  std::map<long, CaseRecord> all;
  for (const auto& dir : dirs) {
    const Json s = summary_of(dir);
    // the config path may differ between machines: the hash says whether it is the same config
    for (const char* k : {"config_hash", "seed", "cases_requested", "learning_trials"})
      if (s.at(k) != m.summary.at(k))
        throw BatchMismatch(dir + ": " + k + " differs from " + dirs.front() + " (another batch)");
    for (auto& r : ReadJournal(dir, m.key)) {
      auto [it, fresh] = all.emplace(r.index, r);
      // the same case from two folders must agree in everything but its wall time
      auto content = [](const CaseRecord& c) {
        auto j = CaseToJson(c);
        j.erase("wall_s");
        return j.dump();
      };
      if (!fresh && content(it->second) != content(r))
        throw BatchMismatch(dir + ": case " + std::to_string(r.index) + " differs between folders");
    }
  }
  const long n = m.summary.at("cases_requested").get<long>();
  std::string missing;
  for (long i = 0; i < n; ++i) {
    auto it = all.find(i);
    if (it == all.end()) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    else m.records.push_back(it->second);
  }
  if (!missing.empty()) throw BatchMismatch("merge: cases missing from the folders: " + missing);
  // the whole-run summary: the shards' header without the shard, statistics over every case
  m.summary.erase("shard");
  m.summary["statistics"] = BatchStatistics(m.records, m.summary.at("learning_trials").get<int>());
  return m;
}

Json BatchSummary(const Config& config, const std::string& config_source, std::uint64_t seed,
                  long cases_requested, const std::vector<CaseRecord>& records, const std::string& shard) {
  const auto& p = config.perturb;
  Json j{{"gearsim_version", kVersion},
         {"command", "perturb"},
         {"config_source", config_source},
         {"config_hash", ConfigHash(config)},
         {"seed", seed},
         {"cases_requested", cases_requested},
         {"learning_trials", config.learning.trials}};
  if (!shard.empty()) j["shard"] = shard;
  j["sigma"] = Json{{"stiffness", p.sigma_stiffness},   {"speed", p.sigma_speed},
                    {"resistance", p.sigma_resistance}, {"backlash", p.sigma_backlash},
                    {"damping", p.sigma_damping},       {"load", p.sigma_load},
                    {"te", p.sigma_te},                 {"inertia_pinion", p.sigma_inertia_pinion},
                    {"inertia_gear", p.sigma_inertia_gear}, {"noise_scale_um", p.noise_scale_um},
                    {"factor_floor", p.factor_floor}};
  j["statistics"] = BatchStatistics(records, config.learning.trials);
  return j;
}

std::string CasesCsv(const std::vector<CaseRecord>& records) {
  std::string s = CasesCsvHeader();
  for (const auto& r : records) s += CaseCsvRow(r);
  return s;
}

}  // namespace gearilc
