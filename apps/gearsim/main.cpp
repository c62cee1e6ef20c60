// gearsim: nonsmooth spur-gear contact vibration under variable speed, and its suppression
// by bounded line-of-action force learning (CF-ILC). One file per subcommand.

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>

#include "common.hpp"
#include "gearilc/io/keys.hpp"

#include "gearilc/config/lexical.hpp"
#include "gearilc/io/nominal.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/model/plausibility.hpp"
#include "gearilc/io/trace_h5.hpp"
#include "gearilc/version.hpp"

namespace gearsim {

namespace {
std::vector<std::string>& Argv() {
  static std::vector<std::string> argv;
  return argv;
}
}  // namespace

void SetArgv(int argc, char** argv) { Argv().assign(argv, argv + argc); }
gearilc::io::Invocation Invoked(const std::string& command) { return {command, Argv()}; }

void AddConfigOptions(CLI::App* cmd, ConfigArgs* args) {
  cmd->add_option("config", args->path,
                  "YAML config file ('-': standard input; none: the built-in nominal case, see gearsim config)");
  cmd->add_option("--set", args->sets,
                  "override a config key, key.path=value (YAML value, repeatable; see gearsim keys)")
      ->allow_extra_args(false);
  cmd->add_flag("--strict", args->strict,
                "a plausibility warning (a mesh frequency, damping ratio or deflection no gear has: docs/config.md) "
                "is an error, exit 2");
}

gearilc::Config LoadOrFail(const ConfigArgs& args, const std::vector<std::string>& extra, bool print_derived) {
  std::vector<std::string> all = args.sets;
  all.insert(all.end(), extra.begin(), extra.end());
  gearilc::Config cfg;
  try {
    if (args.path.empty()) {
      std::fprintf(stderr, "gearsim: no config given: running the built-in nominal case "
                           "(configs/nominal.yaml; `gearsim config` prints it)\n");
      cfg = gearilc::LoadNominalConfig(all);
    } else {
      cfg = gearilc::LoadConfig(args.path, all);
    }
  } catch (const gearilc::ConfigError& e) {
    throw CommandError{kExitBadInput, e.what()};
  }
  // what a gear dynamicist checks first, and a word where it is no gear's: the pair, or each
  // drivetrain mesh between its two bodies (its load from the drivetrain's statics)
  std::vector<std::pair<std::string, gearilc::PlausibilityReport>> reports;
  if (cfg.drivetrain.empty()) {
    reports.push_back({"", gearilc::CheckPlausibility(gearilc::ApplyTerms(cfg.gear, cfg.terms), cfg.task)});
  } else {
    const auto& d = cfg.drivetrain;
    for (std::size_t i = 0; i < d.meshes.size(); ++i) {
      gearilc::GearParams g = gearilc::ApplyTerms(d.meshes[i].params, gearilc::BothTerms(cfg.terms, d.meshes[i].terms));
      g.inertia_pinion_kg_m2 = d.bodies[static_cast<std::size_t>(d.BodyIndex(d.meshes[i].pinion))].inertia_kg_m2;
      g.inertia_gear_kg_m2 = d.bodies[static_cast<std::size_t>(d.BodyIndex(d.meshes[i].gear))].inertia_kg_m2;
      reports.push_back({"drivetrain.meshes[" + std::to_string(i) + "]", gearilc::CheckPlausibility(g, cfg.task)});
    }
  }
  std::size_t warned = 0;
  for (std::size_t r = 0; r < reports.size(); ++r) {
    const auto& [prefix, p] = reports[r];
    if (print_derived) {
      if (prefix.empty()) {
        std::printf("derived: %s\n", p.Brief().c_str());
      } else {
        // a drivetrain mesh: its two bodies alone (the train's modes: gearsim modes)
        std::printf("derived: mesh %s between its two bodies alone: f_n %.1f Hz, damping ratio %.3g (the "
                    "drivetrain's modes: gearsim modes)\n",
                    cfg.drivetrain.meshes[r].name.c_str(), p.natural_frequency_Hz, p.damping_ratio);
      }
    }
    for (const auto& w : p.warnings) {
      if (!prefix.empty() && w.key.rfind("load.", 0) == 0) continue;  // the pair's load: not a drivetrain's
      std::string key = w.key;
      if (!prefix.empty()) key = gearilc::MeshKeyPath(r, key);
      std::fprintf(stderr, "gearsim: %s: %s: %s\n", args.strict ? "error" : "warning", key.c_str(), w.message.c_str());
      ++warned;
    }
  }
  std::fflush(stdout);
  if (args.strict && warned > 0)
    throw CommandError{kExitBadInput, "--strict: " + std::to_string(warned) +
                                          " plausibility warning(s) above; fix the config, or drop --strict"};
  return cfg;
}

void PrintMetricsTable(const std::vector<const gearilc::TrialOutcome*>& trials, const char* first) {
  int w = 26;  // the first column fits the longest name ("stage1.no_contact_nonlinearity")
  for (const auto* t : trials) w = std::max(w, static_cast<int>(t->name.size()));
  std::printf("%-*s %11s %11s %10s %10s %9s %6s %8s %s\n", w, first, "DTE_AC_um", "Fmesh_AC_kN",
              "DTE_p2p_um", "F_p2p_kN", "loss_%", "reeng", "impacts", "check");
  for (const auto* t : trials) {
    const auto& m = t->metrics;
    std::string verdict = "-";
    if (t->check) {
      double worst = 0;
      for (const auto& c : t->check->metrics) worst = std::max(worst, c.rel_change);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s (max rel change %.2g)",
                    t->check->all_converged ? "converged" : "NOT CONVERGED", worst);
      verdict = buf;
    }
    std::printf("%-*s %11.4f %11.4f %10.3f %10.4f %9.3f %6ld %8ld %s\n", w, t->name.c_str(), m.dte_ac_rms_um,
                m.mesh_force_ac_rms_kN, m.dte_p2p_um, m.mesh_force_p2p_kN, m.contact_loss_pct,
                m.reengagements, m.impacts_in_window, verdict.c_str());
  }
  std::printf("mid window; reeng: samples where contact resumes on the grid (the paper's count); impacts: located "
              "re-engagements and flank switches (one inside a sample interval is not on the grid)\n");
  // a row of impacts without re-engagements (no backlash): the flanks switch with no dead zone
  std::string flank_only;
  for (const auto* t : trials)
    if (t->metrics.reengagements == 0 && t->metrics.impacts_in_window > 0)
      flank_only += (flank_only.empty() ? "" : ", ") + t->name;
  if (!flank_only.empty())
    std::printf("%s: impacts but 0 re-engagements: without a dead zone contact is never lost, and every impact is a "
                "flank switch\n", flank_only.c_str());
}

void PrintMeshTable(const std::vector<std::pair<std::string, const gearilc::TrialMetrics*>>& rows, const char* first) {
  if (rows.empty() || rows.front().second->meshes.size() < 2) return;
  int w = 26;
  for (const auto& [name, m] : rows) w = std::max(w, static_cast<int>(name.size()));
  std::printf("\nper mesh, mid window: DTE AC RMS [um] / mesh-force AC RMS [kN] / contact loss [%%] / re-engagements\n");
  std::printf("%-*s", w, first);
  for (const auto& mm : rows.front().second->meshes) std::printf("  %-30s", mm.name.c_str());
  std::printf("\n");
  for (const auto& [name, m] : rows) {
    std::printf("%-*s", w, name.c_str());
    for (const auto& mm : m->meshes) {
      char cell[64];
      std::snprintf(cell, sizeof cell, "%.3f / %.4f / %.2f / %ld", mm.metrics.dte_ac_rms_um,
                    mm.metrics.mesh_force_ac_rms_kN, mm.metrics.contact_loss_pct, mm.metrics.reengagements);
      std::printf("  %-30s", cell);
    }
    std::printf("\n");
  }
}

// what was printed must have reached standard output: a full disk or /dev/full is exit 4
int CheckStdout(int code) {
  std::cout.flush();
  const bool bad = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!bad) return code;
  const int err = errno;
  std::fprintf(stderr, "gearsim: error: cannot write to standard output: %s\n",
               err ? std::strerror(err) : "write error");
  return code == 0 ? kExitRuntime : code;
}

int Main(int argc, char** argv);

// the nearest of names to typed, within two edits (or none)
std::string Nearest(const std::string& typed, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = 3;
  for (const auto& n : names)
    if (const std::size_t d = gearilc::config::EditDistance(typed, n); d < best_d) best_d = d, best = n;
  return best;
}

}  // namespace gearsim

int main(int argc, char** argv) {
  const int code = gearsim::CheckStdout(gearsim::Main(argc, argv));
  // every output stage has cleaned up by now; HDF5's own library end would crash on a file
  // whose write failed (a full disk), so skip it then
  if (gearilc::io::HDF5FileLeftOpen()) {
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}

int gearsim::Main(int argc, char** argv) {
  // Ctrl-C or SIGTERM: the staged outputs go, then exit 128 + the signal
  gearilc::io::InstallInterruptCleanup();
  gearsim::SetArgv(argc, argv);
  CLI::App app{"gearsim: nonsmooth spur-gear contact vibration and bounded line-of-action force learning"};
  app.set_version_flag("--version", std::string("gearsim ") + gearilc::kVersion);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 done; 2 bad input (config, --set or flags, or an --out that may not be used: another "
      "command's folder, files gearsim did not write, a folder in use), nothing written; 3 a solver failure, "
      "reported with its time and state, or a metric that is not finite, nothing written (perturb: every case "
      "failed, the summary says which); 4 an IO or other runtime error, naming the path (standard output "
      "included); 130 interrupted (Ctrl-C; 143 SIGTERM): the staged outputs are removed, finished batch items "
      "stay journaled.");
  gearsim::SetupRun(app);
  gearsim::SetupAblate(app);
  gearsim::SetupPerturb(app);
  gearsim::SetupCompare(app);
  gearsim::SetupModes(app);
  gearsim::SetupSweep(app);
  gearsim::SetupSensitivity(app);
  gearsim::SetupRig(app);
  gearsim::SetupFmu(app);
  gearsim::SetupCalibrate(app);
  gearsim::SetupMerge(app);
  gearsim::SetupKeys(app);
  gearsim::SetupConfig(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ConversionError& e) {
    // "Could not convert: --cases = 1e2" says what but not how
    std::string what = e.what();
    const auto eq = what.find(" = ");
    if (eq != std::string::npos && what.rfind("Could not convert: ", 0) == 0)
      what = what.substr(19, eq - 19) + ": expected a whole number, got '" + what.substr(eq + 3) + "'";
    std::cerr << what << "\nRun with --help for more information.\n";
    return gearsim::kExitBadInput;
  } catch (const CLI::ParseError& e) {
    // a misspelt subcommand: CLI11 says only that one is required
    if (argc > 1 && argv[1][0] != '-' && std::string(e.what()).find("subcommand is required") != std::string::npos) {
      std::vector<std::string> names;
      for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
      const std::string best = gearsim::Nearest(argv[1], names);
      std::cerr << "gearsim: unknown subcommand '" << argv[1] << "'"
                << (best.empty() ? std::string() : " (did you mean '" + best + "'?)")
                << "\nRun with --help for the subcommands.\n";
      return gearsim::kExitBadInput;
    }
    // a misspelt flag of a subcommand: CLI11 says only that it was not expected
    const std::string what = e.what();
    if (const auto at = what.find("not expected: --"); argc > 1 && at != std::string::npos) {
      const std::string typed = what.substr(at + 14, what.find_first_of(" =\n", at + 14) - (at + 14));
      std::vector<std::string> names;
      for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
        if (sub->get_name() == argv[1])
          for (const auto* o : sub->get_options())
            for (const auto& l : o->get_lnames()) names.push_back("--" + l);
      const std::string best = gearsim::Nearest(typed, names);
      if (!best.empty()) {
        std::cerr << "gearsim " << argv[1] << ": unknown flag '" << typed << "' (did you mean '" << best
                  << "'?)\nRun with --help for more information.\n";
        return gearsim::kExitBadInput;
      }
    }
    app.exit(e);
    return gearsim::kExitBadInput;
  } catch (const gearilc::io::OutputRefused& e) {
    std::cerr << "gearsim: " << e.what() << "\n";
    return gearsim::kExitBadInput;
  } catch (const gearsim::CommandError& e) {
    std::cerr << "gearsim: " << e.message << "\n";
    return e.code;
  } catch (const gearilc::SolverFailure& e) {
    std::cerr << "gearsim: solver failure: " << e.what() << "\n";
    return gearsim::kExitSolver;
  } catch (const std::exception& e) {
    std::cerr << "gearsim: error: " << e.what() << "\n";
    return gearsim::kExitRuntime;
  } catch (...) {
    std::cerr << "gearsim: error: an unexpected failure (not a std::exception)\n";
    return gearsim::kExitRuntime;
  }
  return 0;
}
