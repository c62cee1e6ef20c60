#include "gearilc/experiments/batch.hpp"




namespace gearilc {

std::vector<long> ShardCases(long cases, int shard_index, int shard_count) {
  return ShardItems(cases, shard_index, shard_count);
}

std::string BatchKey(const std::string& config_hash, std::uint64_t seed, const std::string& version) {
  return config_hash + "-seed-" + std::to_string(seed) + "-gearsim-" + version;
}

BatchResult RunBatch(const LearningProblem& problem, const PerturbOptions& perturb, const BatchOptions& o,
                     CaseStore* store) {
  RequireValid(problem);
  RequireValid(perturb.Check());
  EngineOptions e;
  e.items = o.cases;
  e.jobs = o.jobs;
  e.shard_index = o.shard_index;
  e.shard_count = o.shard_count;
  e.on_progress = o.on_progress;
  auto run = RunItems<CaseRecord>(e, store, [&](long i) { return RunCase(problem, perturb, o.seed, i, o.on_case); });
  BatchResult result;
  result.records = std::move(run.records);
  result.resumed = run.resumed;
  result.wall_s = run.wall_s;
  return result;
}

}  // namespace gearilc
