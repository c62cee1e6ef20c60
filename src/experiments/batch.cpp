#include "gearilc/experiments/batch.hpp"

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <thread>

#include "gearilc/config/config.hpp"
#include "gearilc/version.hpp"

namespace gearilc {

std::vector<long> ShardCases(long cases, int shard_index, int shard_count) {
  std::vector<long> out;
  for (long i = shard_index - 1; i < cases; i += shard_count) out.push_back(i);
  return out;
}

std::string BatchKey(const std::string& config_hash, std::uint64_t seed, const std::string& version) {
  return config_hash + "-seed-" + std::to_string(seed) + "-gearsim-" + version;
}

std::string BatchKey(const Config& config, std::uint64_t seed) { return BatchKey(ConfigHash(config), seed, kVersion); }

BatchResult RunBatch(const Config& config, const BatchOptions& o, CaseStore* store) {
  Validate(config);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<long> mine = ShardCases(o.cases, o.shard_index, o.shard_count);

  // resume: every stored case of this batch is taken as finished
  std::map<long, CaseRecord> done;
  for (auto& r : store->Load()) done.emplace(r.index, std::move(r));
  std::vector<long> todo;
  BatchResult result;
  for (long i : mine) {
    if (done.count(i)) ++result.resumed;
    else todo.push_back(i);
  }

  // workers take the next case from a shared counter; each result is stored at once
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
        const CaseRecord r = RunCase(config, o.seed, todo[slot], o.on_case);
        store->Save(r);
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

  // every record comes back through the store: resumed and fresh cases are read alike
  std::map<long, CaseRecord> all;
  for (auto& r : store->Load()) all.emplace(r.index, std::move(r));
  for (long i : mine) {
    auto it = all.find(i);
    if (it == all.end()) throw std::runtime_error("case " + std::to_string(i) + " missing from the journal");
    result.records.push_back(it->second);
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace gearilc
