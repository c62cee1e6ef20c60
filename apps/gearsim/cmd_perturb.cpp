// gearsim perturb CONFIG --cases N: the paired Monte Carlo batch of section 3.6

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sched.h>
#include <thread>

#include "common.hpp"
#include "gearilc/experiments/batch.hpp"
#include "gearilc/io/batch_folder.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/io/reference.hpp"
#include "gearilc/version.hpp"
#include "gearilc/io/trace_h5.hpp"

namespace gearsim {

namespace {

struct PerturbCmdOptions {
  ConfigArgs config;
  long cases = 100;
  long seed = -1;  // -1: the config's perturb.seed
  int jobs = 0;    // 0: the number of cores
  std::string shard = "1/1";
  std::string out = "out/perturb";
  int trials = -1;
  bool save_traces = false;
  bool force = false;
};

// DIR/traces/case_NNNNN.h5 for one case: its baseline and selected (trade-off) trial, the
// selected input, and the case's own config; written whole under a temporary name, then
// renamed, so a case's file is either complete or absent
void WriteCaseTraces(const std::string& dir, const gearilc::CaseRecord& r, const gearilc::Config& cfg,
                     gearilc::LearningRun& run) {
  using namespace gearilc;
  RestoreRecords(cfg, {0, r.selected_trial}, &run);  // records the memory rule dropped
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(dir) / "traces";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw std::runtime_error("cannot create " + folder.string() + ": " + ec.message());
  char name[32];
  std::snprintf(name, sizeof name, "case_%05ld.h5", r.index);
  const fs::path final_path = folder / name,
                 tmp = folder / (std::string(".") + name + ".tmp" + std::to_string(::getpid()));
  const int sel = r.selected_trial;
  std::vector<io::NamedTrial> named = {{"baseline", &run.results[0], "the case's baseline (trial 0)"}};
  std::vector<io::GroupLink> links;
  if (sel > 0) {
    named.push_back({"trial_" + std::to_string(sel), &run.results[static_cast<std::size_t>(sel)],
                     "learning trial " + std::to_string(sel) + "; tradeoff"});
    links.push_back({"tradeoff", "trial_" + std::to_string(sel)});
  }
  io::InputRows u;
  u.t_s = run.t_s;
  u.trials = {0};
  u.u_kN = {run.u_exec_kN[0]};
  if (sel > 0) {
    u.trials.push_back(sel);
    u.u_kN.push_back(run.u_exec_kN[static_cast<std::size_t>(sel)]);
  }
  // several channels: u_exec/<actuator>, the same two rows of each
  for (const auto& c : run.channels) {
    io::InputRows::Channel ch{c.actuator, c.unit, c.feedback_mesh, {c.u_exec[0]}};
    if (sel > 0) ch.rows.push_back(c.u_exec[static_cast<std::size_t>(sel)]);
    u.channels.push_back(std::move(ch));
  }
  try {
    io::WriteTraceH5(tmp.string(), named, links, &u, cfg);
  } catch (...) {
    fs::remove(tmp, ec);  // no partial file left behind (a full disk)
    throw;
  }
  fs::rename(tmp, final_path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + final_path.string() + ": " + ec.message());
}

// the statistics beside the paper's (Sec. 3.6, a 100-case batch)
// paper: the batch is a whole 100-case batch, so its counts compare with the paper's
void PrintStatistics(const gearilc::BatchStatistics& st, bool paper_counts) {
  const auto& p = gearilc::io::Reference()["paper"]["section_3_6"];
  auto n = [&](const char* k) { return p[k].get<double>(); };
  const auto &pd = p["dte_suppression_pct"], &pf = p["force_suppression_pct"];
  const auto &d = st.dte_suppression_pct, &f = st.force_suppression_pct;
  std::printf("%-34s %10s %10s %18s\n", "", "mean", "median", "IQR");
  std::printf("%-34s %10.2f %10.2f %8.2f - %7.2f   (paper %.2f / %.2f / %.2f-%.2f)\n", "DTE suppression %", d.mean,
              d.median, d.q1, d.q3, pd["mean"].get<double>(), pd["median"].get<double>(), pd["q1"].get<double>(),
              pd["q3"].get<double>());
  std::printf("%-34s %10.2f %10.2f %8.2f - %7.2f   (paper %.2f / %.2f / %.2f-%.2f)\n", "mesh-force suppression %",
              f.mean, f.median, f.q1, f.q3, pf["mean"].get<double>(), pf["median"].get<double>(),
              pf["q1"].get<double>(), pf["q3"].get<double>());
  std::printf("cases %ld, completed %ld, failed %ld\n", st.cases, st.completed, st.failed);
  // a count compares with the paper's only over a whole batch of its 100 cases; otherwise per 100
  auto count = [&](long c, const char* key) {
    char buf[96];
    if (paper_counts) std::snprintf(buf, sizeof buf, "%ld (paper %.0f)", c, n(key));
    else
      std::snprintf(buf, sizeof buf, "%ld (%.1f per 100 cases; paper %.0f of 100)", c,
                    st.cases > 0 ? 100.0 * static_cast<double>(c) / static_cast<double>(st.cases) : 0.0, n(key));
    return std::string(buf);
  };
  std::printf("both positive %s, DTE >= 0 %s, force >= 0 %s\n", count(st.both_positive, "both_positive").c_str(),
              count(st.dte_nonnegative, "dte_nonnegative").c_str(), count(st.force_nonnegative, "force_nonnegative").c_str());
  std::printf("selected trials: median contact loss %.3f %% (paper %.2f), median re-engagements %.1f (%.0f)\n",
              st.selected_contact_loss_pct_median, n("selected_contact_loss_pct_median"),
              st.selected_reengagements_median, n("selected_reengagements_median"));
  std::printf("selected-trial histogram:");
  for (std::size_t j = 0; j < st.selected_trial_histogram.size(); ++j)
    std::printf(" %zu:%ld", j, st.selected_trial_histogram[j]);
  // the paper's Figure 12 (Sec. 3.6), most selected first, from data/reference.json
  std::vector<std::pair<long, std::string>> paper;
  for (const auto& [trial, count] : p["selected_trial_histogram"].items()) paper.push_back({count.get<long>(), trial});
  std::sort(paper.begin(), paper.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::printf("\n(paper over 100 cases:");
  for (std::size_t i = 0; i < paper.size(); ++i)
    std::printf("%s trial %s: %ld", i ? "," : "", paper[i].second.c_str(), paper[i].first);
  std::printf("; the rest less often)\n");
  std::printf("audit: unsafe executed %s, retained %ld (paper %.0f); without rollback executed %s, retained %ld; "
              "fell back to baseline %s\n",
              count(st.unsafe_executed, "unsafe_executed").c_str(), st.unsafe_retained, n("unsafe_retained"),
              count(st.norollback_unsafe_executed, "norollback_unsafe_executed").c_str(), st.norollback_unsafe_retained,
              count(st.fallback_to_baseline, "fallback_to_baseline").c_str());
  if (!paper_counts)
    std::printf("(a batch of %ld cases%s: the distributions compare with the paper's; the counts per 100 cases only "
                "roughly)\n", st.cases, st.cases == 100 ? ", a shard" : "");
}

void Perturb(const PerturbCmdOptions& opt) {
  using namespace gearilc;
  std::vector<std::string> flags;
  if (opt.trials >= 0) flags.push_back("learning.trials=" + std::to_string(opt.trials));
  const Config cfg = LoadOrFail(opt.config, flags);
  RefuseVariation(cfg, "perturb");
  const auto [si, sn] = ParseShard(opt.shard);
  if (opt.cases < 1) throw CommandError{kExitBadInput, "--cases: must be at least 1"};
  BatchOptions b;
  b.cases = opt.cases;
  b.seed = opt.seed >= 0 ? static_cast<std::uint64_t>(opt.seed) : cfg.perturb.seed;
  b.jobs = opt.jobs > 0 ? opt.jobs : UsableCores();
  b.shard_index = si;
  b.shard_count = sn;
  // the folder: writable, ours alone, its journal this batch's (or refused untouched), and
  // no completion mark of an earlier run left in it
  io::OutputStage stage(opt.out, "perturb", io::OutputStage::Mode::kInPlace, opt.force);
  const std::string key = BatchKey(ConfigHash(cfg), b.seed, kVersion);
  try {
    (void)io::ReadJournal(opt.out, key);
  } catch (const BatchMismatch& e) {
    if (!opt.force) throw CommandError{kExitBadInput, std::string(e.what()) + " (or --force to start it afresh)"};
    std::fprintf(stderr, "gearsim: --force: %s held another batch; starting afresh\n", opt.out.c_str());
    stage.Clear();
  }
  io::RemoveCompletionMark(opt.out);
  std::printf("gearsim perturb %s --cases %ld --seed %llu%s -> %s (%d jobs)\n", ConfigLabel(opt.config).c_str(), b.cases,
              static_cast<unsigned long long>(b.seed), sn > 1 ? (" --shard " + opt.shard).c_str() : "", opt.out.c_str(),
              b.jobs);
  std::fflush(stdout);
  Progress progress("perturb", "cases");
  b.on_progress = [&](long d, long t, long r) { progress(d, t, r); };
  if (opt.save_traces)
    b.on_case = [&opt, &cfg](const CaseRecord& r, const LearningProblem& p, LearningRun& run) {
      WriteCaseTraces(opt.out, r, WithProblem(cfg, p), run);
    };
  BatchResult res;
  try {
    io::FolderJournal journal(opt.out, key);
    res = RunBatch(cfg, cfg.perturb, b, &journal);
  } catch (const BatchMismatch& e) {
    throw CommandError{kExitBadInput, e.what()};
  }
  const BatchStatistics stats = ComputeBatchStatistics(res.records, cfg.learning.trials);
  const io::Json summary = io::BatchSummary(
      Invoked("perturb"), io::BatchHeaderOf(cfg, b.seed, b.cases, sn > 1 ? opt.shard : std::string()), stats);
  stage.WriteText("cases.csv", io::CasesCsv(res.records));
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.Commit();
  std::printf("%zu cases (%ld resumed) in %.1f s wall with %d jobs\n", res.records.size(), res.resumed, res.wall_s,
              b.jobs);
  if (res.records.empty()) {
    std::printf("no cases in this shard (%ld cases split %d ways): statistics are null\n", b.cases, sn);
    return;
  }
  PrintStatistics(stats, sn == 1 && b.cases == 100);
  if (stats.completed == 0)
    throw CommandError{kExitSolver, "every case failed (the solver's reports are in " + opt.out +
                                        "/cases.csv); the statistics are null"};
}

}  // namespace

void SetupPerturb(CLI::App& app) {
  auto opt = std::make_shared<PerturbCmdOptions>();
  auto* cmd = app.add_subcommand("perturb", "The paired Monte Carlo batch: baseline, CF-ILC and the no-rollback audit per case");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--cases", opt->cases, "number of cases in the batch")->check(WholeNonNegative())->capture_default_str();
  cmd->add_option("--seed", opt->seed, "batch seed (default: perturb.seed)")->check(WholeNonNegative());
  AddBatchFlags(cmd, &opt->jobs, &opt->shard, &opt->out, "cases with case % n == i - 1");
  cmd->add_flag("--save-traces", opt->save_traces,
                "write DIR/traces/case_NNNNN.h5 per case: its baseline and selected trial (off: the statistics only)");
  cmd->add_option("--trials", opt->trials, "learning trials per case (default: learning.trials)")
      ->check(WholeNonNegative());
  AddForceFlag(cmd, &opt->force);
  cmd->callback([opt]() { Perturb(*opt); });
}

}  // namespace gearsim
