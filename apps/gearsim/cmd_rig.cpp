// gearsim rig init|report|status|select: the CF-ILC learner between the trials of a real rig

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common.hpp"
#include "gearilc/experiments/rig.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/io/rig_folder.hpp"
#include "gearilc/version.hpp"

namespace gearsim {

namespace {

namespace fs = std::filesystem;

struct RigInitOptions {
  ConfigArgs config;
  std::string out = "out/rig";
  bool force = false;
};
struct RigReportOptions {
  std::string dir, measured, measures;
};
struct RigDirOptions {
  std::string dir;
};

std::string In(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

std::string Text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError{kExitRuntime, "cannot read " + path};
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string RecordName(int trial) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "records/trial_%04d.csv", trial);
  return buf;
}

// a rig folder's session, replayed from its journal; the journal's decisions are checked
// against the replay (a folder edited by hand, or of another gearsim, is refused)
struct Loaded {
  gearilc::Config config;
  std::unique_ptr<gearilc::RigSession> session;
  std::vector<gearilc::io::Json> journal;
  gearilc::io::Json rig;
};

// the folder's lock, once it is a rig folder
std::unique_ptr<gearilc::io::FolderLock> Lock(const std::string& dir) {
  if (!fs::exists(In(dir, "rig.json")))
    throw CommandError{kExitBadInput, dir + ": not a rig folder (no rig.json; gearsim rig init CONFIG --out " + dir + ")"};
  return std::make_unique<gearilc::io::FolderLock>(dir);
}

Loaded Load(const std::string& dir) {
  using namespace gearilc;
  Loaded l;
  try {
    l.rig = io::Json::parse(Text(In(dir, "rig.json")));
  } catch (const std::exception& e) {
    throw CommandError{kExitRuntime, In(dir, "rig.json") + ": not valid JSON: " + e.what()};
  }
  try {
    l.config = LoadConfig(In(dir, "config.yaml"));
  } catch (const ConfigError& e) {
    throw CommandError{kExitBadInput, std::string(e.what()) + " (the session's config, written by rig init)"};
  }
  if (ConfigHash(l.config) != l.rig.at("config_hash").get<std::string>())
    throw CommandError{kExitBadInput, In(dir, "config.yaml") + ": its hash " + ConfigHash(l.config) + " is not the session's (" +
                                          l.rig.at("config_hash").get<std::string>() +
                                          "): the config or a table it names changed since rig init"};
  l.session = std::make_unique<RigSession>(l.config);
  l.journal = io::ReadRigJournal(dir);
  const double fs_Hz = l.config.sampling.rate_Hz;
  for (const auto& line : l.journal) {
    const int j = line.at("trial");
    if (j != l.session->next_trial())
      throw CommandError{kExitRuntime, In(dir, "trials.jsonl") + ": trial " + std::to_string(j) + " where trial " +
                                           std::to_string(l.session->next_trial()) + " was expected"};
    const RigRecord rec = io::ReadRigRecord(In(dir, line.at("record").get<std::string>()), l.session->samples(), fs_Hz,
                                            l.session->meshes(), nullptr);
    const RigTrial& t = l.session->Report(rec, io::RigMeasuresOf(line, l.session->meshes()));
    if ((t.trial == 0 || t.decision.retained) != line.at("retained").get<bool>())
      throw CommandError{kExitRuntime, In(dir, "trials.jsonl") + ": trial " + std::to_string(j) +
                                           "'s decision differs on replay (a folder of another gearsim version?)"};
  }
  return l;
}

// next_input.csv is the session's next input, or it is written again (a crash between the
// journal line and the input leaves the previous one); returns whether it had to be
bool RestoreInput(const std::string& dir, const Loaded& l) {
  const std::string want =
      gearilc::io::RigInputCsv(l.session->NextInputs(), l.session->input_columns(), l.config.sampling.rate_Hz);
  const std::string path = In(dir, "next_input.csv");
  std::string have;
  if (fs::exists(path)) have = Text(path);
  if (have == want) return false;
  gearilc::io::WriteDurably(path, want);
  return true;
}

void Init(const RigInitOptions& opt) {
  using namespace gearilc;
  const Config cfg = LoadOrFail(opt.config);
  RefuseVariation(cfg, "rig");
  if (cfg.domain == gearilc::LearningDomain::kAngle)
    throw CommandError{kExitBadInput, "rig: learning.domain: angle is not offered on a rig yet (its records would need "
                                      "each trial's measured angle): use time"};
  // a config the rig learner cannot run is refused before anything is written
  std::unique_ptr<RigSession> made;
  try {
    made = std::make_unique<RigSession>(cfg);
  } catch (const std::invalid_argument& e) {
    throw CommandError{kExitBadInput, ConfigLabel(opt.config) + ": " + e.what()};
  }
  const RigSession& session = *made;
  io::OutputStage stage(opt.out, "rig", io::OutputStage::Mode::kReplace, opt.force);
  const std::string input = io::RigInputCsv(session.NextInputs(), session.input_columns(), cfg.sampling.rate_Hz);
  const io::Json rig{{"gearsim_version", kVersion},
                     {"config_hash", ConfigHash(cfg)},
                     {"config_source", ConfigLabel(opt.config)},
                     {"samples", session.samples()},
                     {"rate_Hz", cfg.sampling.rate_Hz},
                     {"horizon_s", cfg.task.horizon_s},
                     {"inputs", session.input_columns()},
                     {"meshes", session.meshes()}};
  stage.WriteText("config.yaml", ToYaml(cfg));
  stage.WriteText("rig.json", rig.dump(2) + "\n");
  stage.WriteText("next_input.csv", input);
  stage.Commit();
  fs::create_directories(In(opt.out, "records"));
  std::string inputs, records;
  for (const auto& c : session.input_columns()) inputs += (inputs.empty() ? "" : ",") + c;
  for (const auto& m : session.meshes()) records += (records.empty() ? "" : ",") + (m.empty() ? "" : m + ".") + "dte_um";
  std::printf("gearsim rig init %s -> %s: run the baseline (trial 0) with %s/next_input.csv (%s; %zu samples at %g Hz, "
              "all 0), then gearsim rig report %s --measured TRIAL.csv (t_s,%s)\n",
              ConfigLabel(opt.config).c_str(), opt.out.c_str(), opt.out.c_str(), inputs.c_str(), session.samples(),
              cfg.sampling.rate_Hz, opt.out.c_str(), records.c_str());
}

void Report(const RigReportOptions& opt) {
  using namespace gearilc;
  const auto lock = Lock(opt.dir);
  Loaded l = Load(opt.dir);
  if (RestoreInput(opt.dir, l))
    throw CommandError{kExitBadInput, In(opt.dir, "next_input.csv") +
                                          " was not the input the learner proposed last (changed, or a crash came "
                                          "between the journal and the input); it is written again: run trial " +
                                          std::to_string(l.session->next_trial()) + " with it, then report"};
  std::string warning;
  RigRecord rec;
  std::vector<RigMeasures> measures;
  try {
    rec = io::ReadRigRecord(opt.measured, l.session->samples(), l.config.sampling.rate_Hz, l.session->meshes(), &warning);
    if (!opt.measures.empty()) measures = io::ReadRigMeasures(opt.measures, l.session->meshes());
  } catch (const ConfigError& e) {
    throw CommandError{kExitBadInput, e.what()};
  }
  if (!warning.empty()) std::fprintf(stderr, "gearsim: warning: %s\n", warning.c_str());
  RigTrial t;
  try {
    t = l.session->Report(rec, measures);
  } catch (const std::invalid_argument& e) {
    throw CommandError{kExitBadInput, opt.measured + ": " + e.what()};
  } catch (const SolverFailure& e) {  // a figure of the record that is not finite (values near 1e308)
    throw CommandError{kExitBadInput, opt.measured + ": " + e.what()};
  }
  // the record as read, then the decision (fsynced), then the next input
  const std::string name = RecordName(t.trial);
  fs::create_directories(In(opt.dir, "records"));
  io::WriteDurably(In(opt.dir, name), io::RigRecordCsv(rec, l.session->meshes(), l.config.sampling.rate_Hz));
  const std::string next =
      io::RigInputCsv(l.session->NextInputs(), l.session->input_columns(), l.config.sampling.rate_Hz);
  io::AppendRigJournal(opt.dir, io::RigTrialJson(t, measures, l.session->meshes(), name, Fnv1a(next)));
  io::WriteDurably(In(opt.dir, "next_input.csv"), next);
  const auto& m = t.metrics;
  if (t.trial == 0) {
    std::printf("trial 0 (baseline): DTE AC RMS %.4f um, force AC RMS %.4f kN, contact loss %.3f %%, %ld re-engagements%s\n",
                m.dte_ac_rms_um, m.mesh_force_ac_rms_kN, m.contact_loss_pct, m.reengagements,
                measures.empty() ? " (contact and force estimated from the DTE)" : "");
  } else {
    std::string failed;
    for (const auto& f : t.decision.failed) failed += (failed.empty() ? "" : ", ") + f;
    std::printf("trial %d: %s%s; DTE AC RMS %.4f um, force AC RMS %.4f kN, contact loss %.3f %%, %ld re-engagements; "
                "gain %.4g -> %.4g\n",
                t.trial, t.decision.retained ? "retained" : "rolled back", failed.empty() ? "" : (" (" + failed + ")").c_str(),
                m.dte_ac_rms_um, m.mesh_force_ac_rms_kN, m.contact_loss_pct, m.reengagements, t.decision.gamma_used,
                t.decision.gamma_next);
  }
  PrintMeshTable({{std::to_string(t.trial), &t.metrics}}, "trial");  // a drivetrain: every mesh's figures
  std::printf("next: trial %d with %s\n", l.session->next_trial(), In(opt.dir, "next_input.csv").c_str());
}

void Status(const RigDirOptions& opt) {
  using namespace gearilc;
  const auto lock = Lock(opt.dir);
  const Loaded l = Load(opt.dir);
  if (RestoreInput(opt.dir, l))
    std::fprintf(stderr, "gearsim: %s was not the learner's last proposal; it is written again\n",
                 In(opt.dir, "next_input.csv").c_str());
  const auto& trials = l.session->trials();
  if (trials.empty()) {
    std::printf("%s: no trial reported yet; run the baseline with next_input.csv\n", opt.dir.c_str());
    return;
  }
  const auto scores = l.session->Scores();
  std::printf("%-5s %-11s %10s %11s %8s %6s %8s %8s %9s  %s\n", "trial", "verdict", "DTE_AC_um", "Fmesh_AC_kN", "loss_%",
              "reeng", "I_DTE%", "I_F%", "gain", "estimated");
  for (const auto& t : trials) {
    const auto& m = t.metrics;
    std::string est;
    if (!t.AllForcesMeasured()) est = "force";
    if (!t.measures_given) est += est.empty() ? "contact" : ", contact";
    if (t.trial == 0) {
      std::printf("%-5d %-11s %10.4f %11.4f %8.3f %6ld %8s %8s %9s  %s\n", 0, "baseline", m.dte_ac_rms_um,
                  m.mesh_force_ac_rms_kN, m.contact_loss_pct, m.reengagements, "", "", "", est.c_str());
      continue;
    }
    const auto& s = scores[static_cast<std::size_t>(t.trial - 1)];
    std::printf("%-5d %-11s %10.4f %11.4f %8.3f %6ld %8.2f %8.2f %9.4g  %s\n", t.trial,
                t.decision.retained ? "retained" : "rolled back", m.dte_ac_rms_um, m.mesh_force_ac_rms_kN,
                m.contact_loss_pct, m.reengagements, s.I_dte_rms, s.I_force_rms, t.decision.gamma_used, est.c_str());
  }
  if (l.session->meshes().size() > 1) {
    // as gearsim run's table: the learning mesh above (several channels: the means over the
    // meshes in I_DTE% and I_F%)
    std::vector<std::pair<std::string, const gearilc::TrialMetrics*>> rows;
    for (const auto& t : trials) rows.emplace_back(std::to_string(t.trial), &t.metrics);
    PrintMeshTable(rows, "trial");
    std::printf(l.session->multi_channel()
                    ? "DTE_AC_um .. reeng above: the learning mesh's; I_DTE%%, I_F%%: the means over the meshes\n"
                    : "the table above: the learning mesh's (the learner's); the other meshes are reported\n");
  }
  std::printf("next: trial %d with %s\n", l.session->next_trial(), In(opt.dir, "next_input.csv").c_str());
}

void Select(const RigDirOptions& opt) {
  using namespace gearilc;
  const auto lock = Lock(opt.dir);
  const Loaded l = Load(opt.dir);
  if (l.session->trials().size() < 2) {
    std::printf("%s: no learning trial reported yet (the representatives are picked among trials 1, 2, ...)\n",
                opt.dir.c_str());
    return;
  }
  const auto scores = l.session->Scores();
  const learner::Selection s = l.session->Select(scores);
  auto line = [&](const char* what, int j) {
    if (j == 0) {
      std::printf("%-12s 0 (no retained trial qualifies: the baseline)\n", what);
      return;
    }
    const auto& sc = scores[static_cast<std::size_t>(j - 1)];
    std::printf("%-12s %d: I_DTE %.2f %%, I_F %.2f %%, S_RMS %.2f, C_u %.3f\n", what, j, sc.I_dte_rms, sc.I_force_rms,
                sc.S_rms, sc.C_u);
  };
  line("performance", s.performance);
  line("p2p", s.p2p);
  line("trade-off", s.tradeoff);
  const io::Json j{{"performance", s.performance}, {"p2p", s.p2p}, {"tradeoff", s.tradeoff},
                   {"trials", static_cast<long>(l.session->trials().size()) - 1}};
  io::WriteDurably(In(opt.dir, "selection.json"), j.dump(2) + "\n");
  std::printf("-> %s\n", In(opt.dir, "selection.json").c_str());
}

}  // namespace

void SetupRig(CLI::App& app) {
  auto* rig = app.add_subcommand("rig", "CF-ILC between the trials of a real rig: a learner that reads what the rig "
                                        "measured and writes the next input");
  rig->require_subcommand(1);
  auto init = std::make_shared<RigInitOptions>();
  auto* ci = rig->add_subcommand("init", "Start a session: DIR/next_input.csv is the baseline's input (zeros)");
  AddConfigOptions(ci, &init->config);
  ci->add_option("--out", init->out, "the session's folder")->capture_default_str();
  AddForceFlag(ci, &init->force);
  ci->callback([init]() { Init(*init); });
  auto report = std::make_shared<RigReportOptions>();
  auto* cr = rig->add_subcommand("report", "Judge the trial that ran DIR/next_input.csv and write the next input");
  cr->add_option("dir", report->dir, "the session's folder")->required();
  cr->add_option("--measured", report->measured, "the trial's record: t_s,dte_um[,mesh_force_kN] (CSV; several meshes: t_s,<mesh>.dte_um[,<mesh>.mesh_force_kN] per mesh)")->required();
  cr->add_option("--measures", report->measures,
                 "its contact measures: {contact_loss_pct, reengagements, mesh_force_peak_kN} (JSON; several meshes: one "
                 "such object per mesh, by name; without: estimated from the DTE)");
  cr->callback([report]() { Report(*report); });
  auto status = std::make_shared<RigDirOptions>();
  auto* cs = rig->add_subcommand("status", "The learning table so far");
  cs->add_option("dir", status->dir, "the session's folder")->required();
  cs->callback([status]() { Status(*status); });
  auto sel = std::make_shared<RigDirOptions>();
  auto* cl = rig->add_subcommand("select", "The representative trials (performance, p2p, trade-off) so far");
  cl->add_option("dir", sel->dir, "the session's folder")->required();
  cl->callback([sel]() { Select(*sel); });
}

}  // namespace gearsim
