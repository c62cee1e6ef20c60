#pragma once
// The parameter sweep: a full grid over numeric config keys, each point an uncontrolled
// trial (or a CF-ILC learning run), on the batch engine (engine.hpp). With continuation the
// points of one swept key run as a branch, upward or downward, each point starting from the
// state the previous one ended in, so a nonlinear frequency response shows its jumps and
// hysteresis; a branch is one item of the engine, its points sequential.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "gearilc/experiments/problem.hpp"
#include "gearilc/experiments/sensitivity.hpp"
#include "gearilc/metrics/metrics.hpp"

namespace gearilc {

// one swept key: its path and its values, in the file's units
struct SweepAxis {
  std::string key;
  std::vector<double> values;
  bool integer = false;  // an integer key: the values are whole numbers
};

enum class Continuation { kNone, kUp, kDown, kBoth };

struct SweepSpec {
  std::vector<SweepAxis> axes;  // the grid: the last axis varies fastest
  bool learning = false;        // per point the CF-ILC learning, not one uncontrolled trial
  Continuation continuation = Continuation::kNone;
  // a sensitivity study: the points are the design's rows, not a grid (the axes name the
  // keys, their values empty)
  std::optional<SensitivityDesign> design;

  long Points() const;  // the grid's size (LONG_MAX when it would overflow a long)
  long Items() const;   // engine items: points, or branches with continuation
  // the values of grid point p, one per axis
  std::vector<double> ValuesAt(long point) const;
  // the --set assignments of grid point p
  std::vector<std::string> OverridesAt(long point) const;
};

inline constexpr int kSweepOrders = 3;  // mesh orders 1..3 of the order amplitudes

// the figures of one point
struct SweepPoint {
  long point = 0;   // grid index
  int branch = 0;   // 0: no continuation, 1: up, 2: down
  std::vector<double> values;
  bool failed = false;
  std::string failure;
  TrialMetrics metrics;  // the uncontrolled trial (the baseline of a learning run)
  std::array<double, kSweepOrders> dte_order_um{}, force_order_kN{};  // mesh orders 1..3, mid window
  // --learning: the trade-off pick (0: none better than the baseline) and its reductions
  int selected_trial = 0;
  TrialMetrics selected;
  double dte_suppression_pct = 0, force_suppression_pct = 0;
  double wall_s = 0;  // not part of any figure
};

// the figures of the points by name, in sweep.csv's column order (a drivetrain's meshes as
// "<mesh>.<figure>"; the trade-off trial's with --learning): the outputs of a sensitivity
// study. failed[p]: point p has no figures (its values are the zeros it holds)
struct PointOutputs {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // per name, per point
  std::vector<bool> failed;
  // per name, per point: the point has no such figure (a mesh or set it lacks: 0 in the CSV,
  // left out of a study's estimators like a failed row)
  std::vector<std::vector<bool>> absent;
};
PointOutputs OutputsOf(const SweepSpec& spec, const std::vector<SweepPoint>& points);
// a sensitivity study's indices, one entry per output of OutputsOf (spec.design set)
std::vector<OutputIndices> AnalyzeSweep(const SweepSpec& spec, const std::vector<SweepPoint>& points);
// the ten window figures a sweep keeps of a trial (and of each mesh), in order
extern const char* const kSweepFigures[10];

// one engine item: one point, or a whole continuation branch
struct SweepItem {
  long index = 0;
  std::vector<SweepPoint> points;
};

// a point's problem from its --set assignments (the app reads the file once and returns the
// config they make, a LearningProblem; a bad assignment throws ConfigError)
using ProblemMaker = std::function<LearningProblem(const std::vector<std::string>& overrides)>;

// one item; a solver failure is recorded in its point, not thrown (a continuation branch
// goes on from the nominal initial state after a failed point)
SweepItem RunSweepItem(const ProblemMaker& make, const SweepSpec& spec, long item);

}  // namespace gearilc
