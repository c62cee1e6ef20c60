#pragma once
// The Table 2 ablation: the full model and six uncontrolled cases, each a change of the model
// terms (and the contact law). The published figures of each case live in
// data/reference.json under its key. On a drivetrain of several meshes each case also runs
// on one mesh at a time ("stage2.no_tvms"), the other meshes whole.

#include <functional>
#include <string>
#include <vector>

#include "gearilc/experiments/trial.hpp"

namespace gearilc {

struct AblationCase {
  std::string key;    // summary key, e.g. "no_tvms"
  std::string label;  // table label
  // the change: terms switched off, and the contact law replaced where it asks
  std::function<void(ModelTerms*, std::string* contact_law)> change;
  bool vibro_impact;  // undamped rows: only the regime is meaningful
  // the case on the whole model: the problem's terms, every mesh's contact law
  void Apply(TrialProblem* c) const;
  // the case on drivetrain mesh m alone
  void ApplyToMesh(TrialProblem* c, std::size_t m) const;
};
const std::vector<AblationCase>& AblationCases();

// one trial of an ablation: a case on the whole model (mesh empty) or on one mesh
struct AblationRun {
  std::string key;    // the case's key, or "<mesh>.<key>"
  std::string label;  // the case's label, with the mesh's name
  std::string mesh;   // the drivetrain mesh it changes alone; empty: every mesh
  const AblationCase* base = nullptr;
};
// the trials of a problem's ablation: every case on the whole model, then, on a drivetrain of
// several meshes, every case but the full model on each mesh in the drivetrain's order
std::vector<AblationRun> AblationPlan(const TrialProblem& problem);
// the trials in AblationPlan order, each named by its key
std::vector<TrialOutcome> RunAblation(const TrialProblem& problem, bool check);

}  // namespace gearilc
