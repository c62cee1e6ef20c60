// The FMU's variables from a config and one instance's life: parameters applied as --set
// overrides, the plant built, and a stepped trial advanced a communication step at a time.

#include "gearilc/io/fmu_model.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/stepped_trial.hpp"
#include "gearilc/io/keys.hpp"

namespace gearilc {

namespace {

// the sections that describe the plant, its task, grid and integrator (the experiments' and
// writers' keys are not the model's)
bool PlantSection(const std::string& section, bool drivetrain) {
  static const std::set<std::string> pair = {"gear", "stiffness", "transmission_error", "contact", "load"};
  static const std::set<std::string> both = {"task", "sampling", "numerics", "disturbance"};
  if (both.count(section)) return true;
  return drivetrain ? section == "drivetrain" : pair.count(section) > 0;
}

// every numeric scalar under node, by its key path
void NumericLeaves(const YAML::Node& node, const std::string& path, std::vector<std::string>* out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      NumericLeaves(kv.second, path.empty() ? key : path + "." + key, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) NumericLeaves(node[i], path + "[" + std::to_string(i) + "]", out);
  } else if (node.IsScalar()) {
    out->push_back(path);
  }
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

// an input or output variable
static FmuVariable Var(std::string name, FmuCausality causality, FmuType type, std::string unit, std::string description,
                int mesh = -1, FmuQuantity quantity = FmuQuantity::kNone, double to_kilo = 1.0) {
  FmuVariable v;
  v.name = std::move(name);
  v.causality = causality;
  v.type = type;
  v.unit = std::move(unit);
  v.description = std::move(description);
  v.mesh = mesh;
  v.quantity = quantity;
  v.to_kilo = to_kilo;
  return v;
}

std::optional<Invalid> FmuRefusal(const Config& config) {
  // the FMU's input is the applied force: an actuator model or a feedback law between the
  // learner and the plant (experiments/control) is not run inside doStep
  if (config.control.feedback.law != FeedbackLaw::kNone)
    return Invalid{"control.feedback.law", "the FMU's input is the applied force and a feedback law is not run inside "
                                           "it: close the loop in the importer, or set control.feedback.law: none"};
  if (!config.control.actuator.ideal())
    return Invalid{"control.actuator", "the FMU's input is the applied force and the actuator's delay, lag and rate "
                                       "limit are not run inside it: model them in the importer, or set them to 0"};
  for (std::size_t i = 0; i < config.control.actuators.size(); ++i)
    if (!config.control.actuators[i].dynamics.ideal())
      return Invalid{"actuators[" + std::to_string(i) + "]",
                     "the FMU's inputs are the applied forces and torques and an actuator's delay, lag and rate limit "
                     "are not run inside it: model them in the importer, or set them to 0"};
  return std::nullopt;
}

std::vector<FmuVariable> FmuVariables(const Config& config) {
  std::vector<FmuVariable> vars;
  auto add = [&](FmuVariable v) {
    v.value_reference = static_cast<unsigned>(vars.size());
    vars.push_back(std::move(v));
  };
  // parameters: the numeric keys of the plant's sections, in the resolved YAML's order
  const bool drivetrain = !config.drivetrain.empty();
  const YAML::Node root = YAML::Load(ToYaml(config));
  for (const auto& kv : root) {
    const std::string section = kv.first.as<std::string>();
    if (!PlantSection(section, drivetrain)) continue;
    std::vector<std::string> paths;
    NumericLeaves(kv.second, section, &paths);
    for (const std::string& p : paths) {
      if (p.rfind("task.variation.", 0) == 0) continue;  // the experiment's trial-to-trial variation
      const config::Key* key = config::NumericKeyAt(p);
      const std::optional<double> value = key ? config::FileValue(config, p) : std::nullopt;
      if (!value) continue;
      FmuVariable v;
      v.name = p;
      v.causality = FmuCausality::kParameter;
      // an integer beyond fmi2Integer (32 bits) is a Real, exact to 2^53
      v.type = key->kind == config::Kind::kInteger && std::fabs(*value) <= 2147483647.0 ? FmuType::kInteger
                                                                                         : FmuType::kReal;
      v.unit = key->unit == "1" ? "" : key->unit;
      v.description = key->doc;
      v.start = *value;
      add(std::move(v));
    }
  }
  // inputs: the first actuator of the paper's pair, or each listed one
  if (config.drivetrain.actuators.empty()) {
    add(Var("u_kN", FmuCausality::kInput, FmuType::kReal, "kN",
            "line-of-action control force, held on the sampling grid (Eq. 18)"));
  } else {
    for (const auto& a : config.drivetrain.actuators) {
      if (a.kind == DrivetrainActuator::Kind::kLineOfAction)
        add(Var(a.name + ".u_kN", FmuCausality::kInput, FmuType::kReal, "kN",
                "line-of-action force on mesh " + a.mesh + ", held on the sampling grid"));
      else
        add(Var(a.name + ".T_N_m", FmuCausality::kInput, FmuType::kReal, "N m",
                "torque on body " + a.body + ", held on the sampling grid", -1, FmuQuantity::kNone, 1e-3));
    }
  }
  // outputs, per mesh (unprefixed for one)
  std::vector<std::string> meshes;
  if (drivetrain) {
    const auto system = MakeSystem(config);
    for (std::size_t m = 0; m < system->mesh_count(); ++m) meshes.push_back(system->MeshName(static_cast<int>(m)));
  }
  const bool prefix = meshes.size() > 1;
  const int n_mesh = std::max<int>(1, static_cast<int>(meshes.size()));
  for (int m = 0; m < n_mesh; ++m) {
    const std::string pre = prefix ? meshes[static_cast<std::size_t>(m)] + "." : "";
    const int mesh = drivetrain ? m : -1;
    const auto out = FmuCausality::kOutput;
    add(Var(pre + "dte_um", out, FmuType::kReal, "um", "dynamic transmission error x_rel at the communication point",
            mesh, FmuQuantity::kDte));
    add(Var(pre + "mesh_force_kN", out, FmuType::kReal, "kN", "mesh force at the communication point (Eq. 14)", mesh,
            FmuQuantity::kMeshForce));
    add(Var(pre + "contact", out, FmuType::kInteger, "", "1 while the teeth are in contact (I_c), 0 in the dead zone",
            mesh, FmuQuantity::kContact));
    add(Var(pre + "contact_losses", out, FmuType::kInteger, "",
            "located contact losses so far (events: contact -> dead zone)", mesh, FmuQuantity::kContactLosses));
    add(Var(pre + "reengagements", out, FmuType::kInteger, "",
            "located re-engagements and flank switches so far (dead zone -> contact)", mesh,
            FmuQuantity::kReengagements));
  }
  return vars;
}

// an initialised instance: the plant, its stepped trial and the events counted so far
struct FmuModel::Session {
  Config config;  // the carried config with the parameters applied
  std::unique_ptr<const HybridSystem> system;
  std::unique_ptr<SteppedTrial> trial;
  std::size_t events_seen = 0;
  std::vector<long> losses, reengagements;  // per mesh
};

FmuModel::FmuModel(std::string yaml_text, std::string source_name)
    : yaml_(std::move(yaml_text)), source_(std::move(source_name)) {
  carried_ = LoadConfigFromString(yaml_, source_);
  if (const auto bad = FmuRefusal(carried_)) throw ConfigError(bad->key + ": " + bad->message);
  vars_ = FmuVariables(carried_);
  Reset();
}

FmuModel::~FmuModel() = default;

void FmuModel::Reset() {
  trial_.reset();
  initialized_ = false;
  values_.assign(vars_.size(), 0.0);
  for (const auto& v : vars_) values_[v.value_reference] = v.start;
}

void FmuModel::Set(unsigned vr, double value) {
  if (vr >= vars_.size()) throw std::invalid_argument("no variable has value reference " + std::to_string(vr));
  const FmuVariable& v = vars_[vr];
  if (v.causality == FmuCausality::kOutput) throw std::invalid_argument(v.name + " is an output: it cannot be set");
  if (v.causality == FmuCausality::kParameter && initialized())
    throw std::invalid_argument(v.name + " is a fixed parameter: set it before initialisation");
  if (!std::isfinite(value)) throw std::invalid_argument(v.name + ": " + Num(value) + " is not a finite number");
  if (v.type == FmuType::kInteger && value != std::round(value))
    throw std::invalid_argument(v.name + ": " + Num(value) + " is not an integer");
  if (v.causality == FmuCausality::kParameter && values_[vr] != value) trial_.reset();  // a preview is stale
  values_[vr] = value;
  if (v.causality == FmuCausality::kInput && trial_) trial_->trial->SetInput(HeldInputs());
}

std::vector<double> FmuModel::HeldInputs() const {
  std::vector<double> u;
  for (const auto& w : vars_)
    if (w.causality == FmuCausality::kInput) u.push_back(values_[w.value_reference] * w.to_kilo);
  return u;
}

double FmuModel::Get(unsigned vr) const {
  if (vr >= vars_.size()) throw std::invalid_argument("no variable has value reference " + std::to_string(vr));
  const FmuVariable& v = vars_[vr];
  if (v.causality != FmuCausality::kOutput) return values_[vr];
  // before initialisation: sample 0 of the trial the parameters set so far describe
  if (!trial_) trial_ = Build();
  const Trace& t = trial_->trial->trace();
  const std::size_t k = t.size() - 1;
  const bool flat = v.mesh < 0;
  const MeshTrace* m = flat ? nullptr : &t.meshes.at(static_cast<std::size_t>(v.mesh));
  switch (v.quantity) {
    case FmuQuantity::kDte: return 1e6 * (flat ? t.x_rel_m[k] : m->x_rel_m[k]);
    case FmuQuantity::kMeshForce: return 1e-3 * (flat ? t.F_mesh_N[k] : m->F_mesh_N[k]);
    case FmuQuantity::kContact: return flat ? t.I_c[k] : m->I_c[k];
    case FmuQuantity::kContactLosses: return static_cast<double>(trial_->losses[flat ? 0 : v.mesh]);
    case FmuQuantity::kReengagements: return static_cast<double>(trial_->reengagements[flat ? 0 : v.mesh]);
    case FmuQuantity::kNone: break;
  }
  return 0.0;
}

std::unique_ptr<FmuModel::Session> FmuModel::Build() const {
  // the parameters changed from the carried config, applied as --set overrides
  std::vector<std::string> overrides;
  for (const auto& v : vars_)
    if (v.causality == FmuCausality::kParameter && values_[v.value_reference] != v.start)
      overrides.push_back(v.name + "=" + Num(values_[v.value_reference]));
  auto s = std::make_unique<Session>();
  s->config = overrides.empty() ? carried_ : LoadConfigFromString(yaml_, source_, overrides);
  // a parameter may change values, not the variables (a mesh more or less); the carried
  // config's are vars_ themselves
  if (!overrides.empty()) {
    const std::vector<FmuVariable> now = FmuVariables(s->config);
    bool same = now.size() == vars_.size();
    for (std::size_t i = 0; same && i < now.size(); ++i) same = now[i].name == vars_[i].name;
    if (!same) throw ConfigError("the parameters set change the model's variables (its meshes or actuators): " +
                                 std::string("an FMU's structure is fixed when it is written"));
  }
  s->system = MakeSystem(s->config);
  s->trial = std::make_unique<SteppedTrial>(*s->system, s->config.sampling, s->config.numerics);
  const std::size_t n_mesh = std::max<std::size_t>(1, s->system->mesh_count());
  s->losses.assign(n_mesh, 0);
  s->reengagements.assign(n_mesh, 0);
  s->trial->SetInput(HeldInputs());
  return s;
}

void FmuModel::Initialize(double stop_time_s) {
  if (!trial_) trial_ = Build();  // (or the preview the outputs were read from)
  const double horizon = trial_->config.task.horizon_s;
  if (stop_time_s > horizon * (1.0 + 1e-12)) {
    trial_.reset();
    throw ConfigError("task.horizon_s: the experiment's stop time " + Num(stop_time_s) +
                      " s is past the task's horizon " + Num(horizon) + " s");
  }
  initialized_ = true;
}

const Config& FmuModel::config() const { return trial_ ? trial_->config : carried_; }

double FmuModel::time_s() const {
  return initialized_ ? static_cast<double>(trial_->trial->sample()) / trial_->trial->rate_Hz() : 0.0;
}

void FmuModel::DoStep(double t_s, double h_s) {
  if (!initialized_) throw std::invalid_argument("doStep before the FMU is initialised");
  SteppedTrial& tr = *trial_->trial;
  const double fs = tr.rate_Hz();
  // the master's time and step in samples; its time may be a sum of steps, whose round-off
  // grows with the number of steps: a relative tolerance
  const long k_now = tr.sample();
  const double steps = h_s * fs;
  const long k_step = std::lround(steps);
  const long k_to = k_now + k_step;
  if (std::fabs(t_s * fs - static_cast<double>(k_now)) > 1e-9 * std::max(1.0, static_cast<double>(k_now)) + 1e-6)
    throw std::invalid_argument("doStep at t = " + Num(t_s) + " s, but the FMU is at " + Num(time_s()) + " s");
  if (!(h_s > 0.0) || std::fabs(steps - static_cast<double>(k_step)) > 1e-9 * std::max(1.0, steps) || k_step < 1)
    throw std::invalid_argument("communication step " + Num(h_s) + " s is not a whole number of sampling periods (" +
                                Num(1.0 / fs) + " s, sampling.rate_Hz " + Num(fs) + ")");
  if (k_to > tr.last_sample())
    throw std::invalid_argument("doStep to t = " + Num(t_s + h_s) + " s is past the task's horizon " +
                                Num(static_cast<double>(tr.last_sample()) / fs) + " s");
  tr.AdvanceTo(k_to);
  // the events located in the step, counted per mesh
  const auto& events = tr.events();
  for (; trial_->events_seen < events.size(); ++trial_->events_seen) {
    const Event& e = events[trial_->events_seen];
    const std::size_t m = static_cast<std::size_t>(std::max(0, e.mesh));
    if (e.kind == EventKind::kContactLoss) ++trial_->losses.at(m);
    if (e.kind == EventKind::kReengagement || e.kind == EventKind::kFlankSwitch) ++trial_->reengagements.at(m);
  }
}

}  // namespace gearilc
