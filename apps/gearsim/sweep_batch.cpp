#include "sweep_batch.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "gearilc/io/batch_folder.hpp"
#include "gearilc/io/keys.hpp"
#include "gearilc/io/nominal.hpp"
#include "gearilc/io/sweep_folder.hpp"
#include "gearilc/version.hpp"

namespace gearsim {

[[noreturn]] void Bad(const std::string& flag, const std::string& text, const std::string& msg) {
  throw CommandError{kExitBadInput, flag + " " + text + ": " + msg};
}

double Number(const std::string& flag, const std::string& text, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) Bad(flag, text, "'" + s + "' is not a number");
  return v;
}

// the key must be a numeric key of the table ("stiffness.harmonics[1].phase_rad" included)
gearilc::SweepAxis Axis(const std::string& flag, const std::string& text) {
  using gearilc::config::Kind;
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) Bad(flag, text, "expected KEY=...");
  gearilc::SweepAxis a;
  a.key = text.substr(0, eq);
  const auto path = gearilc::config::ParseKeyPath(a.key);
  if (!path) Bad(flag, text, "'" + a.key + "' is not a key path (an unclosed '[' or an index that is not a number)");
  const auto* key = gearilc::config::FindKey(path->table_path);
  // an entry of a list of numbers ("planets.position_error_um[0]"): a number in the list's unit
  const std::string& t = path->table_path;
  if (!key && t.size() > 2 && t.compare(t.size() - 2, 2, "[]") == 0)
    if (const auto* list = gearilc::config::FindKey(t.substr(0, t.size() - 2));
        list && list->numbers && !list->unit.empty()) {
      a.integer = false;
      return a;
    }
  if (!key) Bad(flag, text, "'" + a.key + "' is not a config key (gearsim keys lists them)");
  if (key->kind != Kind::kNumber && key->kind != Kind::kInteger)
    Bad(flag, text, "'" + a.key + "' is not a numeric key");
  a.integer = key->kind == Kind::kInteger;
  return a;
}

void ReportFailedPoints(const std::vector<gearilc::SweepPoint>& points, const std::string& noun, const std::string& where,
                        const std::string& also) {
  long failed = 0;
  for (const auto& p : points) failed += p.failed ? 1 : 0;
  if (failed) std::printf("%ld %s failed (the solver's reports are in %s%s)\n", failed, noun.c_str(), where.c_str(), also.c_str());
  if (!points.empty() && failed == static_cast<long>(points.size()))
    throw CommandError{kExitSolver, "every " + noun.substr(0, noun.size() - 1) + " failed (the solver's reports are in " + where + ")"};
}

SweepBatch RunSweepBatch(const SweepBatchOptions& opt, const gearilc::SweepSpec& spec, const std::vector<long>& checks) {
  using namespace gearilc;
  SweepBatch b;
  std::tie(b.shard_index, b.shard_count) = ParseShard(opt.shard);
  // the config: read once; a point is the same text with its --set assignments on top,
  // exactly as `gearsim run --set KEY=VALUE` would load it. The header and the journal's key
  // take the first point's config (a swept key may be one the file lacks)
  b.base = LoadOrFail(opt.config, spec.OverridesAt(0));
  RefuseVariation(b.base, opt.command);
  std::string text;
  if (!opt.config.path.empty() && opt.config.path != "-") {
    std::ifstream in(opt.config.path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  } else if (opt.config.path == "-") {
    throw CommandError{kExitBadInput, opt.command + ": the config cannot come from standard input (each point reads it)"};
  }
  const ProblemMaker make = [&opt, text](const std::vector<std::string>& point) {
    std::vector<std::string> all = opt.config.sets;
    all.insert(all.end(), point.begin(), point.end());
    return opt.config.path.empty() ? LoadNominalConfig(all) : LoadConfigFromString(text, opt.config.path, all);
  };
  // the points' configs are checked before anything runs, on the workers' threads (a load is
  // a few ms: serial, 40 points held a 2-job sweep to 1.7x); a bad value is exit 2 at once,
  // the first bad point in order reported whatever the threads' timing
  const int jobs = opt.jobs > 0 ? opt.jobs : UsableCores();
  std::vector<std::string> problems(checks.size());
  {
    std::vector<std::thread> pool;
    const std::size_t threads = std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(jobs), checks.size()));
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&, t]() {
        for (std::size_t i = t; i < checks.size(); i += threads) {
          try {
            (void)make(spec.OverridesAt(checks[i]));
          } catch (const ConfigError& e) {
            problems[i] = e.what();
          } catch (const std::exception& e) {  // never let a thread end the process
            problems[i] = std::string("error: ") + e.what();
          }
        }
      });
    for (auto& th : pool) th.join();
  }
  for (std::size_t i = 0; i < checks.size(); ++i)
    if (!problems[i].empty())
      throw CommandError{problems[i].rfind("error: ", 0) == 0 ? kExitRuntime : kExitBadInput,
                         opt.command + " point " + std::to_string(checks[i]) + ": " + problems[i]};

  EngineOptions e;
  e.items = spec.Items();
  e.jobs = b.jobs = jobs;
  e.shard_index = b.shard_index;
  e.shard_count = b.shard_count;
  b.stage = std::make_unique<io::OutputStage>(opt.out, opt.command, io::OutputStage::Mode::kInPlace, opt.force);
  const std::string key = io::SweepKey(ConfigHash(b.base), spec, kVersion);
  try {
    (void)io::SweepJournal(opt.out, key).Load();  // this sweep's journal, or refused untouched
  } catch (const BatchMismatch& err) {
    if (!opt.force) throw CommandError{kExitBadInput, std::string(err.what()) + " (or --force to start it afresh)"};
    std::fprintf(stderr, "gearsim: --force: %s held another %s; starting afresh\n", opt.out.c_str(), opt.command.c_str());
    b.stage->Clear();
  }
  io::RemoveCompletionMark(opt.out);
  Progress progress(opt.command, opt.unit);
  e.on_progress = [&](long d, long t, long r) { progress(d, t, r); };
  try {
    io::SweepJournal journal(opt.out, key);
    b.run = RunItems<SweepItem>(e, &journal, [&](long i) { return RunSweepItem(make, spec, i); });
  } catch (const BatchMismatch& err) {
    throw CommandError{kExitBadInput, err.what()};
  }
  b.points = io::PointsOf(b.run.records);
  return b;
}

}  // namespace gearsim
