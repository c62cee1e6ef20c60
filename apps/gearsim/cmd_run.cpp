// gearsim run CONFIG: the baseline trial 0 and the CF-ILC learning trials (Algorithm 1),
// with representative selection; --no-rollback runs the matched comparator of section 3.5.

#include <algorithm>
#include <cmath>

#include "common.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/io/trace_csv.hpp"
#include "gearilc/io/trace_h5.hpp"
#include "gearilc/experiments/learning.hpp"

namespace gearsim {

namespace {

struct RunOptions {
  ConfigArgs config;
  std::string out = "out/run";
  std::string format;  // h5 | csv; empty: the config's output.format
  std::string save_trials;  // selected | tradeoff | all; empty: the config's output.save_trials
  bool check = false;
  bool no_rollback = false;
  bool force = false;  // --out may hold other files, or another command's output
  int trials = -1;     // override of learning.trials (-1: the config's)
  double kept_records_MiB = -1.0;  // the memory rule's budget (-1: kKeptRecordBytes, 256 MiB)
};

// the per-trial table (the data of Figure 3) and Table 1
void PrintLearning(const gearilc::LearningRun& run) {
  const bool checked = !run.trials.empty() && run.trials.front().check.has_value();
  std::printf("\n%-5s %7s %-9s %10s %11s %8s %8s %7s %5s %7s %7s %7s %7s %-22s%s\n", "trial", "gamma", "verdict",
              "DTE_AC_um", "Fmesh_AC_kN", "I_DTE%", "I_F%", "loss_%", "reeng", "u_pk", "du_max", "S_RMS", "C_u",
              "failed limits", checked ? " check" : "");
  const auto& b = run.baseline.metrics;
  std::printf("%-5d %7s %-9s %10.4f %11.4f %8s %8s %7.3f %5ld %7s %7s %7s %7s\n", 0, "-", "baseline",
              b.dte_ac_rms_um, b.mesh_force_ac_rms_kN, "-", "-", b.contact_loss_pct, b.reengagements, "-",
              "-", "-", "-");
  for (const auto& t : run.trials) {
    std::string failed;
    for (const auto& f : t.decision.failed) failed += (failed.empty() ? "" : ",") + f;
    // retained and safe: accepted; retained although unsafe (the no-rollback comparator): kept, unsafe
    const char* verdict = t.decision.retained ? (t.decision.safe ? "accepted" : "unsafe") : "rejected";
    if (failed.empty()) failed = "-";
    std::string check;
    if (t.check) check = t.check->all_converged ? " converged" : " NOT CONVERGED";
    std::printf("%-5d %7.4f %-9s %10.4f %11.4f %8.2f %8.2f %7.3f %5ld %7.3f %7.3f %7.2f %7.3f %-22s%s\n", t.trial,
                t.decision.gamma_used, verdict, t.metrics.dte_ac_rms_um, t.metrics.mesh_force_ac_rms_kN,
                t.scores.I_dte_rms, t.scores.I_force_rms, t.metrics.contact_loss_pct, t.metrics.reengagements,
                t.input_peak_kN, t.input_max_step_kN, t.scores.S_rms, t.scores.C_u, failed.c_str(), check.c_str());
  }
  std::printf("I_DTE%%, I_F%%: the mid-window DTE and mesh-force AC RMS reductions from the baseline (Eq. 21); "
              "S_RMS: their mean (Eq. 23); u_pk, du_max: the input's peak and largest step [kN]; C_u: the input cost "
              "0.6 u_HF/max + 0.4 jerk/max, the maxima over the %s trials, so it differs between runs that keep "
              "different trials (Eq. 24); %s\n",
              run.rollback ? "kept" : "executed",
              run.rollback ? "a rejected trial was rolled back" : "unsafe: it broke an acceptance limit and was kept "
                                                                 "anyway (the no-rollback comparator)");
  const auto& s = run.selection;
  std::printf("\nselected: performance-optimal trial %d, P2P-optimal trial %d, trade-off trial %d\n",
              s.performance, s.p2p, s.tradeoff);
  const auto& t = run.MetricsOf(s.tradeoff);
  auto pct = [](double a, double b) { return a != 0 ? 100.0 * (b - a) / a : 0.0; };
  if (run.rollback)
    std::printf("\nTable 1: same-initial-condition baseline vs trade-off CF-ILC (trial %d)\n", s.tradeoff);
  else
    std::printf("\nno-rollback comparator: baseline vs its trade-off pick among every executed trial (trial %d; "
                "not the paper's Table 1)\n", s.tradeoff);
  std::printf("%-22s %12s %12s %14s\n", "metric", "baseline", "trade-off", "change");
  std::printf("%-22s %9.2f µm %9.2f µm %+13.2f %%\n", "DTE AC RMS", b.dte_ac_rms_um, t.dte_ac_rms_um,
              pct(b.dte_ac_rms_um, t.dte_ac_rms_um));
  std::printf("%-22s %9.3f kN %9.3f kN %+13.2f %%\n", "Mesh-force AC RMS", b.mesh_force_ac_rms_kN,
              t.mesh_force_ac_rms_kN, pct(b.mesh_force_ac_rms_kN, t.mesh_force_ac_rms_kN));
  std::printf("%-22s %10.2f %% %10.2f %% %+11.2f pp\n", "Contact-loss rate", b.contact_loss_pct,
              t.contact_loss_pct, t.contact_loss_pct - b.contact_loss_pct);
  std::printf("%-22s %12ld %12ld %+14ld\n", "Re-engagement events", b.reengagements, t.reengagements,
              t.reengagements - b.reengagements);
  if (!run.rollback) {
    const auto& term = run.MetricsOf(run.terminal_trial);
    std::printf("\nno-rollback comparator: terminal state (trial %d) DTE %.3f µm, F %.3f kN, loss %.3f %%, "
                "%ld re-engagements; unsafe candidates executed %ld, retained %ld\n",
                run.terminal_trial, term.dte_ac_rms_um, term.mesh_force_ac_rms_kN, term.contact_loss_pct,
                term.reengagements, run.unsafe_executed, run.unsafe_retained);
  } else {
    std::printf("\naudit: unsafe candidates executed %ld, retained %ld; rejected trials:", run.unsafe_executed,
                run.unsafe_retained);
    for (int r : run.rejected) std::printf(" %d", r);
    std::printf("%s\n", run.rejected.empty() ? " none" : "");
  }
}

// several channels: the gain matrix, then per trial each mesh's force reduction and contact
// loss and each channel's input against its bounds
void PrintChannels(const gearilc::Config& cfg, const gearilc::LearningRun& run) {
  if (run.channels.empty()) return;
  const bool joint = run.coordination == gearilc::learner::Coordination::kJoint;
  std::printf("\n%s channels, gains at %g Hz; the table above: DTE_AC_um ... reeng are the learning mesh's, "
              "I_DTE%%, I_F%%, S_RMS the means over the meshes, u_pk and du_max channel %s's\n",
              joint ? "joint" : "parallel", cfg.channels.gain_frequency_Hz, run.channels[0].actuator.c_str());
  std::printf("%-14s", "H [um/unit]");
  for (const auto& c : run.channels) std::printf(" %14s", (c.actuator + " [" + c.unit + "]").c_str());
  std::printf("\n");
  for (std::size_t m = 0; m < run.mesh_names.size(); ++m) {
    std::printf("%-14s", run.mesh_names[m].c_str());
    for (std::size_t c = 0; c < run.channels.size(); ++c) std::printf(" %14.5g", run.H[m][c]);
    std::printf("\n");
  }
  std::printf("\n%-5s", "trial");
  for (const auto& m : run.mesh_names) std::printf(" %-20s", (m + " I_F% / loss%").c_str());
  for (const auto& c : run.channels) std::printf(" %-26s", (c.actuator + " peak / %box / %step").c_str());
  std::printf("\n");
  for (const auto& t : run.trials) {
    std::printf("%-5d", t.trial);
    for (std::size_t m = 0; m < t.mesh_scores.size(); ++m)
      std::printf(" %8.2f / %-9.3f", t.mesh_scores[m].I_force_rms, t.metrics.meshes[m].metrics.contact_loss_pct);
    for (const auto& a : t.channels)
      std::printf(" %8.4g / %6.2f / %-6.2f", a.peak, a.amplitude_active_pct, a.increment_active_pct);
    std::printf("\n");
  }
  std::printf("I_F%%: the mesh's force AC RMS reduction from its baseline; %%box: samples at the amplitude bound; "
              "%%step: steps at the increment bound\n");
}

// the trials trace.h5 holds (output.save_trials), each as trial_J (the baseline as
// baseline), and the roles as links to them: tradeoff, performance, p2p, terminal
// (u_rows: the executed inputs, from which a record the memory rule dropped is simulated again)
void TraceSelection(const gearilc::Config& cfg, const gearilc::LearningRun& run,
                    const std::vector<std::vector<double>>& u_rows, std::vector<gearilc::io::NamedTrial>* named,
                    std::vector<gearilc::io::GroupLink>* links) {
  using gearilc::SaveTrials;
  const auto& sel = run.selection;
  auto group = [](int j) { return j == 0 ? std::string("baseline") : "trial_" + std::to_string(j); };
  std::vector<std::pair<std::string, int>> roles = {{"tradeoff", sel.tradeoff}};
  if (cfg.output.save_trials != SaveTrials::kTradeoff) {
    roles.push_back({"performance", sel.performance});
    roles.push_back({"p2p", sel.p2p});
    roles.push_back({"terminal", run.terminal_trial});
  }
  std::vector<int> keep = {0};
  for (const auto& [role, j] : roles) keep.push_back(j);
  if (cfg.output.save_trials == SaveTrials::kSelected)
    keep.insert(keep.end(), run.rejected.begin(), run.rejected.end());
  if (cfg.output.save_trials == SaveTrials::kAll)
    for (int j = 1; j < static_cast<int>(run.results.size()); ++j) keep.push_back(j);
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  for (int j : keep) {
    std::string what = j == 0 ? "the same-initial-condition baseline (trial 0, no input)"
                              : "learning trial " + std::to_string(j);
    if (j > 0 && std::find(run.rejected.begin(), run.rejected.end(), j) != run.rejected.end())
      what += ", rejected (rolled back)";
    for (const auto& [role, r] : roles)
      if (r == j) what += "; " + role;
    if (run.Dropped(j)) {
      // dropped by the memory rule: simulated again as its group is written, then freed
      const std::vector<double>& u = u_rows[static_cast<std::size_t>(j)];
      named->push_back({group(j), nullptr, what, [&cfg, &u, &run, j] {
        if (j == 0 || !run.channels.empty()) return gearilc::SimulateRecord(cfg, run, j);
        gearilc::TrialProblem p = cfg;
        p.task = gearilc::TrialTask(cfg, j);  // a varied task's own (the config's otherwise)
        return gearilc::SimulateRecord(p, u);
      }});
    } else {
      named->push_back({group(j), &run.results[static_cast<std::size_t>(j)], what});
    }
  }
  for (const auto& [role, j] : roles) links->push_back({role, group(j)});
}

void Run(const RunOptions& opt) {
  using namespace gearilc;
  // the flags are shorthands for keys: validated and recorded like --set
  std::vector<std::string> flags;
  if (!opt.format.empty()) flags.push_back("output.format=" + opt.format);
  if (!opt.save_trials.empty()) flags.push_back("output.save_trials=" + opt.save_trials);
  if (opt.no_rollback) flags.push_back("learning.rollback=false");
  if (opt.trials >= 0) flags.push_back("learning.trials=" + std::to_string(opt.trials));
  Config cfg = LoadOrFail(opt.config, flags);
  // not a key: the budget changes no figure, only which records are simulated again to be written
  if (opt.kept_records_MiB >= 0.0) cfg.kept_record_bytes = static_cast<std::size_t>(opt.kept_records_MiB * 1048576.0);
  // simulate everything first: nothing is written unless every trial finished
  io::OutputStage stage(opt.out, "run", io::OutputStage::Mode::kReplace, opt.force);  // checked before simulating
  LearningRun run = RunLearning(cfg, opt.check);

  const io::Json summary = io::RunSummary(Invoked("run"), cfg, run);

  // traces: the baseline, the trade-off trial, and u_exec of every trial
  const int tradeoff = run.selection.tradeoff;
  if (cfg.output.format == TraceFormat::kH5) {
    io::InputRows u;
    u.t_s = run.t_s;
    for (std::size_t j = 0; j < run.u_exec_kN.size(); ++j) u.trials.push_back(static_cast<int>(j));
    u.u_kN = std::move(run.u_exec_kN);  // moved, not copied: only the writer reads them now
    // several channels: copied, as a dropped record is simulated again from them
    for (const auto& c : run.channels) u.channels.push_back({c.actuator, c.unit, c.feedback_mesh, c.u_exec});
    std::vector<io::NamedTrial> named;
    std::vector<io::GroupLink> links;
    TraceSelection(cfg, run, u.u_kN, &named, &links);
    io::WriteTraceH5(stage.Path("trace.h5"), named, links, &u, cfg);
  } else {
    // a record the memory rule dropped is simulated again for its file, one at a time
    const bool baseline_dropped = run.Dropped(0);
    RestoreRecords(cfg, {0}, &run);
    io::WriteTraceCsv(stage.Path("baseline.csv"), run.results[0]);
    io::WriteEventsCsv(stage.Path("baseline_events.csv"), run.results[0]);
    if (baseline_dropped) DropRecord(0, &run);  // written: freed again
    if (tradeoff > 0) {
      RestoreRecords(cfg, {tradeoff}, &run);
      const auto& tradeoff_result = run.results[static_cast<std::size_t>(tradeoff)];
      io::WriteTraceCsv(stage.Path("tradeoff.csv"), tradeoff_result);
      io::WriteEventsCsv(stage.Path("tradeoff_events.csv"), tradeoff_result);
    }
    stage.WriteText("u_exec.csv", io::InputsCsv(run.u_exec_kN, cfg.sampling.rate_Hz));
    // several channels: one file per actuator, u_exec_<actuator>.csv (columns u_exec_J_kN or _N_m)
    for (const auto& c : run.channels)
      stage.WriteText("u_exec_" + c.actuator + ".csv", io::InputsCsv(c.u_exec, cfg.sampling.rate_Hz, c.unit == "kN" ? "kN" : "N_m"));
  }
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.Commit();

  std::printf("gearsim run %s -> %s\n", ConfigLabel(opt.config).c_str(), opt.out.c_str());
  PrintMetricsTable({&run.baseline}, "trial");
  const auto& s = run.baseline.result.stats;
  const long stages = run.baseline.metrics.events[static_cast<std::size_t>(EventKind::kStageSwitch)];
  std::printf("baseline solver: %ld steps, %ld rhs evals, %ld located switching events (+%ld task stage switches: "
              "%ld in the event table), %.3f s wall\n",
              s.steps, s.rhs_evals, s.root_returns, stages, s.root_returns + stages, s.wall_s);
  if (!run.trials.empty()) PrintLearning(run);
  if (!run.trials.empty()) PrintChannels(cfg, run);
  // a drivetrain: every mesh's figures, the learning mesh's and the others'
  std::vector<std::pair<std::string, const TrialMetrics*>> per_mesh = {{"baseline", &run.baseline.metrics}};
  if (tradeoff > 0) per_mesh.push_back({"trade-off trial " + std::to_string(tradeoff), &run.MetricsOf(tradeoff)});
  PrintMeshTable(per_mesh, "trial");
}

}  // namespace

void SetupRun(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Simulate the baseline trial and the CF-ILC learning trials");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  cmd->add_option("--format", opt->format, "trace format (default: the config's output.format)")
      ->check(CLI::IsMember({"h5", "csv"}));
  cmd->add_option("--save-trials", opt->save_trials,
                  "trials in trace.h5: selected (the representatives, rejected and terminal), tradeoff, all "
                  "(default: output.save_trials)")
      ->check(CLI::IsMember({"selected", "tradeoff", "all"}));
  cmd->add_option("--trials", opt->trials, "learning trials after the baseline (default: learning.trials)")
      ->check(WholeNonNegative());
  cmd->add_flag("--check", opt->check,
                "repeat every trial (its executed input) with tolerances tightened and flag unconverged metrics");
  cmd->add_option("--kept-records-mib", opt->kept_records_MiB,
                  "memory for the trials' records (trace and events) the run keeps; a record that does not fit "
                  "is simulated again, bit for bit, when written (default: 256)")
      ->check(CLI::Range(0.0, 1.0e9));
  AddForceFlag(cmd, &opt->force);
  cmd->add_flag("--no-rollback", opt->no_rollback,
                "the matched comparator: input-constrained ILC that keeps every candidate");
  cmd->callback([opt]() { Run(*opt); });
}

}  // namespace gearsim
