// gearsim perturb CONFIG --cases N: the paired Monte Carlo batch of section 3.6

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "common.hpp"
#include "gearilc/experiments/batch.hpp"
#include "gearilc/io/io.hpp"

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
};

// progress on stderr: a bar on a terminal, a line every tenth (or 10 s) otherwise
class Progress {
 public:
  Progress() : tty_(::isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}
  void operator()(long done, long total, long resumed) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const long fresh = done - resumed;
    const double rate = el > 0 ? fresh / el : 0.0;
    char left[32] = "? s left";  // no estimate before the first fresh case
    if (rate > 0) std::snprintf(left, sizeof left, "%.0f s left", (total - done) / rate);
    if (tty_) {
      const int width = 30;
      const int fill = total ? static_cast<int>(width * done / total) : width;
      std::fprintf(stderr, "\r[%.*s%*s] %ld/%ld cases  %.2f cases/s  %s ", fill,
                   "==============================", width - fill, "", done, total, rate, left);
      if (done == total) std::fputc('\n', stderr);
    } else if (done == total || done - last_ >= std::max(1L, total / 10) || el - last_t_ >= 10.0) {
      std::fprintf(stderr, "perturb: %ld/%ld cases (%ld resumed), %.2f cases/s, %s\n", done, total, resumed, rate,
                   left);
      last_ = done;
      last_t_ = el;
    }
    std::fflush(stderr);
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  long last_ = 0;
  double last_t_ = 0;
};

void PrintStatistics(const gearilc::io::Json& st) {
  const auto& d = st["dte_suppression_pct"];
  const auto& f = st["force_suppression_pct"];
  std::printf("%-34s %10s %10s %18s\n", "", "mean", "median", "IQR");
  std::printf("%-34s %10.2f %10.2f %8.2f - %7.2f   (paper 12.64 / 10.71 / 8.49-13.17)\n", "DTE suppression %",
              d["mean"].get<double>(), d["median"].get<double>(), d["q1"].get<double>(), d["q3"].get<double>());
  std::printf("%-34s %10.2f %10.2f %8.2f - %7.2f   (paper 30.45 / 26.51 / 17.26-40.31)\n", "mesh-force suppression %",
              f["mean"].get<double>(), f["median"].get<double>(), f["q1"].get<double>(), f["q3"].get<double>());
  std::printf("cases %ld, completed %ld, failed %ld\n", st["cases"].get<long>(), st["completed"].get<long>(),
              st["failed"].get<long>());
  std::printf("both positive %ld (paper 94), DTE >= 0 %ld (99), force >= 0 %ld (100)\n",
              st["both_positive"].get<long>(), st["dte_nonnegative"].get<long>(), st["force_nonnegative"].get<long>());
  std::printf("selected trials: median contact loss %.3f %% (paper 0.55), median re-engagements %.1f (5)\n",
              st["selected_contact_loss_pct_median"].get<double>(), st["selected_reengagements_median"].get<double>());
  std::printf("selected-trial histogram:");
  for (const auto& [k, v] : st["selected_trial_histogram"].items()) std::printf(" %s:%ld", k.c_str(), v.get<long>());
  const auto& a = st["audit"];
  std::printf("\naudit: unsafe executed %ld, retained %ld (paper 194, 0); without rollback executed %ld (252), "
              "retained %ld; fell back to baseline %ld (5)\n",
              a["unsafe_executed"].get<long>(), a["unsafe_retained"].get<long>(),
              a["norollback_unsafe_executed"].get<long>(), a["norollback_unsafe_retained"].get<long>(),
              st["fallback_to_baseline"].get<long>());
}

void Perturb(const PerturbCmdOptions& opt) {
  using namespace gearilc;
  std::vector<std::string> flags;
  if (opt.trials >= 0) flags.push_back("learning.trials=" + std::to_string(opt.trials));
  const Config cfg = LoadOrFail(opt.config, flags);
  int si = 0, sn = 0;
  char tail = 0;
  if (std::sscanf(opt.shard.c_str(), "%d/%d%c", &si, &sn, &tail) != 2 || sn < 1 || si < 1 || si > sn)
    throw CommandError{kExitBadInput, "--shard: expected i/n with 1 <= i <= n, got '" + opt.shard + "'"};
  if (opt.cases < 1) throw CommandError{kExitBadInput, "--cases: must be at least 1"};
  BatchOptions b;
  b.cases = opt.cases;
  b.seed = opt.seed >= 0 ? static_cast<std::uint64_t>(opt.seed) : cfg.perturb.seed;
  b.jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  b.shard_index = si;
  b.shard_count = sn;
  b.out = opt.out;
  Progress progress;
  b.on_progress = [&](long d, long t, long r) { progress(d, t, r); };
  BatchResult res;
  try {
    res = RunBatch(cfg, b);
  } catch (const BatchMismatch& e) {
    throw CommandError{kExitBadInput, e.what()};
  }
  const io::Json summary =
      BatchSummary(cfg, opt.config.path, b.seed, b.cases, res.records, sn > 1 ? opt.shard : std::string());
  io::OutputStage stage(opt.out);
  stage.WriteText("cases.csv", CasesCsv(res.records));
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.Commit();
  std::printf("gearsim perturb %s --cases %ld --seed %llu%s -> %s\n", opt.config.path.c_str(), b.cases,
              static_cast<unsigned long long>(b.seed), sn > 1 ? (" --shard " + opt.shard).c_str() : "",
              opt.out.c_str());
  std::printf("%zu cases (%ld resumed) in %.1f s wall with %d jobs\n", res.records.size(), res.resumed, res.wall_s,
              b.jobs);
  PrintStatistics(summary["statistics"]);
}

}  // namespace

void SetupPerturb(CLI::App& app) {
  auto opt = std::make_shared<PerturbCmdOptions>();
  auto* cmd = app.add_subcommand("perturb", "The paired Monte Carlo batch: baseline, CF-ILC and the no-rollback audit per case");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--cases", opt->cases, "number of cases in the batch")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "batch seed (default: perturb.seed)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--jobs,-j", opt->jobs, "worker threads (default: the number of cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--shard", opt->shard, "run only shard i of n (cases with case % n == i - 1)")->capture_default_str();
  cmd->add_option("--out", opt->out, "output folder (re-running into it resumes)")->capture_default_str();
  cmd->add_option("--trials", opt->trials, "learning trials per case (default: learning.trials)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([opt]() { Perturb(*opt); });
}

}  // namespace gearsim
