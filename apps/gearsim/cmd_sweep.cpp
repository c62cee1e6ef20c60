// gearsim sweep CONFIG --param KEY=START:STOP:COUNT[:log] ...: a grid over config keys on the
// batch engine, with continuation branches for nonlinear frequency responses

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <limits>

#include "common.hpp"
#include "sweep_batch.hpp"
#include "gearilc/io/keys.hpp"
#include "gearilc/io/nominal.hpp"
#include "gearilc/io/batch_folder.hpp"
#include "gearilc/io/output_stage.hpp"
#include "gearilc/io/sweep_folder.hpp"
#include "gearilc/version.hpp"

namespace gearsim {

namespace {

struct SweepCmdOptions {
  ConfigArgs config;
  std::vector<std::string> params;  // KEY=START:STOP:COUNT[:log]
  std::vector<std::string> values;  // KEY=v1,v2,...
  bool learning = false;
  std::string continuation = "none";
  int jobs = 0;
  std::string shard = "1/1";
  std::string out = "out/sweep";
  bool force = false;
};

gearilc::SweepAxis Range(const std::string& text) {
  const std::string flag = "--param";
  gearilc::SweepAxis a = Axis(flag, text);
  std::vector<std::string> parts;
  std::stringstream ss(text.substr(text.find('=') + 1));
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (parts.size() != 3 && !(parts.size() == 4 && parts[3] == "log"))
    Bad(flag, text, "expected KEY=START:STOP:COUNT or KEY=START:STOP:COUNT:log");
  const double lo = Number(flag, text, parts[0]), hi = Number(flag, text, parts[1]);
  const double count = Number(flag, text, parts[2]);
  if (count < 1 || count != std::floor(count) || count > 100000) Bad(flag, text, "COUNT must be a whole number in 1..100000");
  const bool log = parts.size() == 4;
  if (log && !(lo > 0 && hi > 0)) Bad(flag, text, "a log range needs START and STOP > 0");
  const long n = static_cast<long>(count);
  for (long i = 0; i < n; ++i) {
    const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    double v = log ? std::exp(std::log(lo) + f * (std::log(hi) - std::log(lo))) : lo + f * (hi - lo);
    if (i == n - 1 && n > 1) v = hi;  // the end exactly as given
    if (i == 0) v = lo;
    if (a.integer) {
      if (std::fabs(v) >= 9.2e18)
        Bad(flag, text, "an integer key needs values within +-9.2e18 (a 64-bit integer)");
      if (std::fabs(v - std::round(v)) > 1e-9 * std::max(1.0, std::fabs(v)))
        Bad(flag, text, "an integer key needs whole values (" + std::to_string(v) + " is not)");
      v = std::round(v);
    }
    a.values.push_back(v);
  }
  return a;
}

gearilc::SweepAxis List(const std::string& text) {
  const std::string flag = "--values";
  gearilc::SweepAxis a = Axis(flag, text);
  std::stringstream ss(text.substr(text.find('=') + 1));
  for (std::string p; std::getline(ss, p, ',');) {
    const double v = Number(flag, text, p);
    if (a.integer && v != std::round(v)) Bad(flag, text, "an integer key needs whole values");
    if (a.integer && std::fabs(v) >= 9.2e18)
      Bad(flag, text, "an integer key needs values within +-9.2e18 (a 64-bit integer), got " + p);
    a.values.push_back(v);
  }
  if (a.values.empty()) Bad(flag, text, "no values");
  return a;
}

constexpr long kMaxSweepPoints = 1000000;
// every point of a grid up to this size is loaded and checked before the sweep starts (a
// config load is about 4 ms: 2000 points are 8 s); a larger grid checks every value of each
// axis (the others at their first value) and every corner of the grid, which catches a bad
// value and the cross-key limits (windows inside the horizon, ...) that are monotone in each
// key; a point that still fails to load is a failed point with its message, not a crash
constexpr long kCheckEveryPointUpTo = 2000;

std::vector<long> PointsToCheck(const gearilc::SweepSpec& spec) {
  const long n = spec.Points();
  std::vector<long> out;
  if (n <= kCheckEveryPointUpTo) {
    for (long p = 0; p < n; ++p) out.push_back(p);
    return out;
  }
  // the stride of each axis: the last varies fastest
  const std::size_t d = spec.axes.size();
  std::vector<long> stride(d, 1);
  for (std::size_t i = d - 1; i-- > 0;) stride[i] = stride[i + 1] * static_cast<long>(spec.axes[i + 1].values.size());
  for (std::size_t i = 0; i < d; ++i)
    for (long v = 0; v < static_cast<long>(spec.axes[i].values.size()); ++v) out.push_back(v * stride[i]);
  if (d < 16)
    for (unsigned mask = 0; mask < (1u << d); ++mask) {
      long p = 0;
      for (std::size_t i = 0; i < d; ++i)
        if (mask & (1u << i)) p += (static_cast<long>(spec.axes[i].values.size()) - 1) * stride[i];
      out.push_back(p);
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void Sweep(const SweepCmdOptions& opt) {
  using namespace gearilc;
  SweepSpec spec;
  for (const auto& p : opt.params) spec.axes.push_back(Range(p));
  for (const auto& v : opt.values) spec.axes.push_back(List(v));
  if (spec.axes.empty()) throw CommandError{kExitBadInput, "sweep: give at least one --param or --values"};
  for (std::size_t i = 0; i < spec.axes.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (spec.axes[i].key == spec.axes[j].key)
        throw CommandError{kExitBadInput, "sweep: " + spec.axes[i].key + " is swept twice"};
  spec.learning = opt.learning;
  if (opt.continuation == "up") spec.continuation = Continuation::kUp;
  else if (opt.continuation == "down") spec.continuation = Continuation::kDown;
  else if (opt.continuation == "both") spec.continuation = Continuation::kBoth;
  if (spec.continuation != Continuation::kNone) {
    if (spec.axes.size() != 1) throw CommandError{kExitBadInput, "--continuation: sweeps one key only"};
    if (spec.learning)
      throw CommandError{kExitBadInput, "--continuation and --learning: a learning run starts every trial from the "
                                        "same initial state, so it cannot continue from the last point's"};
  }
  if (spec.Points() > kMaxSweepPoints) {
    std::string sizes;
    for (const auto& a : spec.axes) sizes += (sizes.empty() ? "" : " x ") + std::to_string(a.values.size());
    throw CommandError{kExitBadInput, "sweep: the grid has " + sizes + " points, more than 10^6 (" +
                                          (spec.Points() == std::numeric_limits<long>::max()
                                               ? std::string("beyond a 64-bit count")
                                               : std::to_string(spec.Points())) +
                                          "): sweep fewer keys or fewer values, or shard it as several sweeps"};
  }
  SweepBatchOptions bo;
  bo.config = opt.config;
  bo.jobs = opt.jobs;
  bo.shard = opt.shard;
  bo.out = opt.out;
  bo.force = opt.force;
  bo.unit = spec.continuation == Continuation::kNone ? "points" : "branches";
  SweepBatch batch = RunSweepBatch(bo, spec, PointsToCheck(spec));
  const auto& points = batch.points;
  const auto& run = batch.run;
  const Config& base = batch.base;
  io::OutputStage& stage = *batch.stage;
  const int sn = batch.shard_count;
  const io::Json summary =
      io::SweepSummary(io::SummaryHeader(Invoked("sweep"), base), spec, sn > 1 ? opt.shard : std::string(), points, run.wall_s);
  stage.WriteText("sweep.csv", io::SweepCsv(spec, points));
  stage.WriteText("summary.json", summary.dump(2) + "\n");
  stage.Commit();
  // a table of the points (the first 40): the swept values and the headline figures
  std::printf("%-6s", "point");
  if (spec.continuation != Continuation::kNone) std::printf(" %-6s", "branch");
  // each swept key by its last path component, as wide as its name
  std::vector<int> width;
  for (const auto& a : spec.axes) {
    const std::string name = a.key.substr(a.key.find_last_of('.') + 1);
    width.push_back(std::max<int>(10, static_cast<int>(name.size())));
    std::printf(" %*s", width.back(), name.c_str());
  }
  std::printf(" %10s %11s %8s %6s %11s%s\n", "DTE_AC_um", "Fmesh_AC_kN", "loss_%", "reeng", "DTE_ord1_um",
              spec.learning ? "  trade-off  I_DTE%   I_F%" : "");
  const std::size_t shown = std::min<std::size_t>(points.size(), 40);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& p = points[i];
    std::printf("%-6ld", p.point);
    if (spec.continuation != Continuation::kNone) std::printf(" %-6s", p.branch == 1 ? "up" : "down");
    for (std::size_t a = 0; a < p.values.size(); ++a) std::printf(" %*.6g", width[a], p.values[a]);
    if (p.failed) {
      std::printf("  failed: %.60s\n", p.failure.c_str());
      continue;
    }
    std::printf(" %10.4f %11.4f %8.3f %6ld %11.4f", p.metrics.dte_ac_rms_um, p.metrics.mesh_force_ac_rms_kN,
                p.metrics.contact_loss_pct, p.metrics.reengagements, p.dte_order_um[0]);
    if (spec.learning) std::printf("  %9d %7.2f %6.2f", p.selected_trial, p.dte_suppression_pct, p.force_suppression_pct);
    std::printf("\n");
  }
  if (shown < points.size()) std::printf("... %zu more points in sweep.csv\n", points.size() - shown);
  std::printf("DTE_ord1_um: DTE amplitude at the first mesh order (Z_p per pinion turn), mid window%s\n",
              spec.learning ? "; I_DTE%, I_F%: the trade-off trial's DTE and mesh-force AC RMS reductions" : "");
  std::printf("gearsim sweep %s: %zu points (%ld items, %ld resumed) in %.1f s wall with %d jobs -> %s/sweep.csv\n",
              ConfigLabel(opt.config).c_str(), points.size(), static_cast<long>(run.records.size()), run.resumed,
              run.wall_s, batch.jobs, opt.out.c_str());
  ReportFailedPoints(points, "points", opt.out + "/sweep.csv");
}

}  // namespace

void SetupSweep(CLI::App& app) {
  auto opt = std::make_shared<SweepCmdOptions>();
  auto* cmd = app.add_subcommand("sweep", "A grid over config keys: an uncontrolled trial (or a learning run) per point");
  AddConfigOptions(cmd, &opt->config);
  cmd->add_option("--param", opt->params, "KEY=START:STOP:COUNT[:log], repeatable (the grid's last axis varies fastest)");
  cmd->add_option("--values", opt->values, "KEY=v1,v2,..., repeatable");
  cmd->add_flag("--learning", opt->learning, "run the CF-ILC learning per point and report the trade-off trial");
  cmd->add_option("--continuation", opt->continuation,
                  "up | down | both: one key, each point from the previous point's final state")
      ->check(CLI::IsMember({"none", "up", "down", "both"}))
      ->capture_default_str();
  AddBatchFlags(cmd, &opt->jobs, &opt->shard, &opt->out, "items with item % n == i - 1");
  AddForceFlag(cmd, &opt->force);
  cmd->callback([opt]() { Sweep(*opt); });
}

}  // namespace gearsim
