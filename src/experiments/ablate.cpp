#include "gearilc/experiments/ablate.hpp"

#include <algorithm>

namespace gearilc {

const std::vector<AblationCase>& AblationCases() {
  // the published figures of each case are in data/reference.json under its key
  static const std::vector<AblationCase> cases = {
      {"full", "Full model, no control", [](ModelTerms*, std::string*) {}, false},
      {"no_backlash", "No backlash", [](ModelTerms* t, std::string*) { t->backlash = false; }, false},
      {"no_contact_nonlinearity", "No contact nonlinearity",
       [](ModelTerms* t, std::string* law) {
         t->backlash = false;
         *law = "linear";
       }, false},
      {"no_tvms", "No TVMS", [](ModelTerms* t, std::string*) { t->tvms = false; }, false},
      {"no_contact_damping", "No contact damping", [](ModelTerms* t, std::string*) { t->contact_damping = false; },
       true},
      {"no_speed_resistance", "No speed-dependent resistance",
       [](ModelTerms* t, std::string*) { t->speed_resistance = false; }, false},
      {"combined_removal", "Combined removal",
       [](ModelTerms* t, std::string*) {
         t->contact_damping = false;
         t->speed_resistance = false;
       }, true},
  };
  return cases;
}

void AblationCase::Apply(TrialProblem* c) const {
  std::string law;  // set only by a case that replaces the law
  change(&c->terms, &law);
  if (law.empty()) return;
  c->gear.contact_law = law;
  for (auto& m : c->drivetrain.meshes) m.params.contact_law = law;  // every mesh's law
}

void AblationCase::ApplyToMesh(TrialProblem* c, std::size_t m) const {
  DrivetrainMesh& mesh = c->drivetrain.meshes.at(m);
  change(&mesh.terms, &mesh.params.contact_law);
}

std::vector<AblationRun> AblationPlan(const TrialProblem& problem) {
  std::vector<AblationRun> plan;
  for (const auto& c : AblationCases()) plan.push_back({c.key, c.label, "", &c});
  const auto& meshes = problem.drivetrain.meshes;
  if (meshes.size() < 2) return plan;  // one mesh: its cases are the whole model's
  for (const auto& m : meshes) {
    // a mesh's speed resistance is its line-of-action loads' (a torque load is a body's)
    bool loaded = false;
    for (const auto& l : problem.drivetrain.loads) loaded = loaded || l.mesh == m.name;
    // what is in effect on this mesh: a term switched off, or with nothing to act on (no
    // harmonics, no backlash, no damping, no load), is off
    const GearParams& g = m.params;
    const auto effective = [&](ModelTerms t) {
      t.tvms = t.tvms && (g.stiffness_model != StiffnessModel::kHarmonics || !g.harmonics.empty());
      t.backlash = t.backlash && g.half_backlash_m > 0.0;
      t.contact_damping = t.contact_damping && g.contact_damping_N_s_per_m > 0.0;
      t.speed_resistance = t.speed_resistance && loaded;
      return t;
    };
    const ModelTerms now = BothTerms(problem.terms, m.terms);
    // a case that changes nothing on this mesh, or what an earlier case changed, is left out
    std::vector<std::pair<ModelTerms, std::string>> seen = {{effective(now), g.contact_law}};
    for (const auto& c : AblationCases()) {
      ModelTerms t = now;
      std::string law = g.contact_law;
      c.change(&t, &law);
      t = effective(t);
      if (std::find(seen.begin(), seen.end(), std::pair{t, law}) != seen.end()) continue;
      seen.push_back({t, law});
      plan.push_back({m.name + "." + c.key, c.label + ", " + m.name + " only", m.name, &c});
    }
  }
  return plan;
}

std::vector<TrialOutcome> RunAblation(const TrialProblem& problem, bool check) {
  std::vector<TrialOutcome> out;
  for (const auto& run : AblationPlan(problem)) {
    TrialProblem cfg = problem;
    if (run.mesh.empty()) {
      run.base->Apply(&cfg);
    } else {
      run.base->ApplyToMesh(&cfg, static_cast<std::size_t>(cfg.drivetrain.MeshIndex(run.mesh)));
    }
    out.push_back(RunTrial(cfg, run.key, check));
  }
  return out;
}

}  // namespace gearilc
