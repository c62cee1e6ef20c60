#include "gearilc/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace gearilc {

namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kRpm = 2.0 * kPi / 60.0;

// edit distance, for "did you mean" on misspelled keys
std::size_t Distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// where each key path was read from, so later validation can point at it
struct Context {
  std::string file;
  std::map<std::string, YAML::Mark> marks;

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& key, const std::string& msg) const {
    std::ostringstream os;
    os << file << ":" << (mark.line >= 0 ? mark.line + 1 : 1) << ":"
       << (mark.column >= 0 ? mark.column + 1 : 1) << ": " << key << ": " << msg;
    throw ConfigError(os.str());
  }
  // a validation failure of a key path: point at the key if it was read, else at its section
  [[noreturn]] void Fail(const Invalid& bad) const {
    std::string key = bad.key;
    while (!key.empty()) {
      auto it = marks.find(key);
      if (it != marks.end()) Fail(it->second, bad.key, bad.message);
      const auto dot = key.find_last_of(".[");
      key = dot == std::string::npos ? "" : key.substr(0, dot);
    }
    Fail(YAML::Mark(), bad.key, bad.message);
  }
};

std::string Describe(const YAML::Node& n) {
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a sequence";
  if (n.IsNull()) return "nothing";
  return "'" + n.Scalar() + "'";
}

// reads one mapping; remembers which keys it consumed and rejects the rest
class MapReader {
 public:
  MapReader(Context* ctx, const YAML::Node& node, std::string path)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) ctx_->Fail(node_.Mark(), path_.empty() ? "(top level)" : path_,
                                   "expected a mapping, got " + Describe(node_));
    ctx_->marks[path_] = node_.Mark();
  }

  std::string Key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  // the child node for key, or an undefined node when absent and not required
  YAML::Node Get(const std::string& k, bool required) {
    allowed_.insert(k);
    YAML::Node n = node_[k];
    if (!n.IsDefined()) {
      if (!required) return n;
      // a near miss among the keys present is a misspelling: point at it
      for (const auto& kv : node_) {
        const std::string other = kv.first.as<std::string>();
        if (Distance(other, k) <= 2 && !node_[k].IsDefined())
          ctx_->Fail(kv.first.Mark(), Key(other), "unknown key (did you mean '" + k + "'?)");
      }
      ctx_->Fail(node_.Mark(), Key(k), "missing required key");
    }
    ctx_->marks[Key(k)] = n.Mark();
    return n;
  }

  double Number(const std::string& k, std::optional<double> def = std::nullopt) {
    YAML::Node n = Get(k, !def);
    if (!n.IsDefined()) return *def;
    if (!n.IsScalar()) ctx_->Fail(n.Mark(), Key(k), "expected a number, got " + Describe(n));
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) ctx_->Fail(n.Mark(), Key(k), "must be finite");
      return v;
    } catch (const YAML::BadConversion&) {
      ctx_->Fail(n.Mark(), Key(k), "expected a number, got " + Describe(n));
    }
  }

  long Integer(const std::string& k, std::optional<long> def = std::nullopt) {
    YAML::Node n = Get(k, !def);
    if (!n.IsDefined()) return *def;
    if (!n.IsScalar()) ctx_->Fail(n.Mark(), Key(k), "expected an integer, got " + Describe(n));
    try {
      return n.as<long>();
    } catch (const YAML::BadConversion&) {
      ctx_->Fail(n.Mark(), Key(k), "expected an integer, got " + Describe(n));
    }
  }

  bool Bool(const std::string& k, bool def) {
    YAML::Node n = Get(k, false);
    if (!n.IsDefined()) return def;
    try {
      if (!n.IsScalar()) throw YAML::BadConversion(n.Mark());
      return n.as<bool>();
    } catch (const YAML::BadConversion&) {
      ctx_->Fail(n.Mark(), Key(k), "expected true or false, got " + Describe(n));
    }
  }

  // one of a fixed set of words
  std::string Choice(const std::string& k, const std::vector<std::string>& options,
                     const std::string& def) {
    YAML::Node n = Get(k, false);
    if (!n.IsDefined()) return def;
    const std::string v = n.IsScalar() ? n.Scalar() : "";
    for (const auto& o : options)
      if (v == o) return v;
    std::string list;
    for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
    ctx_->Fail(n.Mark(), Key(k), "expected one of " + list + ", got " + Describe(n));
  }

  // an optional sub-mapping (an empty reader over an empty map when absent)
  std::optional<MapReader> Section(const std::string& k, bool required) {
    YAML::Node n = Get(k, required);
    if (!n.IsDefined()) return std::nullopt;
    return MapReader(ctx_, n, Key(k));
  }

  // every key of the mapping must have been asked for
  void Finish() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (allowed_.count(k)) continue;
      std::string best;
      std::size_t best_d = 3;
      for (const auto& a : allowed_) {
        const auto d = Distance(k, a);
        if (d < best_d) best_d = d, best = a;
      }
      ctx_->Fail(kv.first.Mark(), Key(k),
                 "unknown key" + (best.empty() ? std::string() : " (did you mean '" + best + "'?)"));
    }
  }

  Context* ctx() const { return ctx_; }

 private:
  Context* ctx_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> allowed_;
};

// each section reads into its struct; defaults are the struct's own
void ReadGear(MapReader& top, Config* c) {
  auto r = *top.Section("gear", true);
  c->gear.module_m = r.Number("module_mm") * 1e-3;
  c->gear.teeth_pinion = static_cast<int>(r.Integer("teeth_pinion"));
  c->gear.teeth_gear = static_cast<int>(r.Integer("teeth_gear"));
  c->gear.pressure_angle_rad = r.Number("pressure_angle_deg") * kPi / 180.0;
  c->gear.inertia_pinion_kg_m2 = r.Number("inertia_pinion_kg_m2");
  c->gear.inertia_gear_kg_m2 = r.Number("inertia_gear_kg_m2");
  r.Finish();

  auto s = *top.Section("stiffness", true);
  c->gear.mesh_stiffness_N_per_m = s.Number("mean_N_per_m");
  c->gear.stiffness_floor_ratio = s.Number("min_ratio", 0.5);
  c->gear.harmonics.clear();
  YAML::Node hs = s.Get("harmonics", false);
  if (hs.IsDefined()) {
    if (!hs.IsSequence()) r.ctx()->Fail(hs.Mark(), "stiffness.harmonics", "expected a sequence, got " + Describe(hs));
    for (std::size_t i = 0; i < hs.size(); ++i) {
      MapReader h(s.ctx(), hs[i], "stiffness.harmonics[" + std::to_string(i) + "]");
      StiffnessHarmonic sh;
      sh.order = static_cast<int>(h.Integer("order"));
      sh.amplitude_N_per_m = h.Number("amplitude_ratio") * c->gear.mesh_stiffness_N_per_m;
      sh.phase_rad = h.Number("phase_rad");
      h.Finish();
      c->gear.harmonics.push_back(sh);
    }
  }
  s.Finish();

  auto te = *top.Section("transmission_error", true);
  c->gear.te_amplitude_m = te.Number("amplitude_um") * 1e-6;
  te.Finish();

  auto ct = *top.Section("contact", true);
  c->gear.contact_law =
      ct.Choice("law", {"unilateral", "linear"}, "unilateral") == "linear" ? ContactLaw::kLinear
                                                                           : ContactLaw::kUnilateral;
  c->gear.half_backlash_m = ct.Number("half_backlash_um") * 1e-6;
  c->gear.contact_damping_N_s_per_m = ct.Number("damping_N_s_per_m");
  c->gear.separated_damping_N_s_per_m = ct.Number("separated_damping_N_s_per_m", 0.0);
  ct.Finish();

  auto ld = *top.Section("load", true);
  c->gear.static_load_N = ld.Number("static_N");
  c->gear.speed_linear_N_s_per_rad = ld.Number("speed_linear_N_s_per_rad");
  c->gear.speed_quadratic_N_s2_per_rad2 = ld.Number("speed_quadratic_N_s2_per_rad2");
  ld.Finish();
}

void ReadTask(MapReader& top, Config* c) {
  auto t = *top.Section("task", true);
  c->task.high_speed_rad_per_s = t.Number("high_speed_rpm") * kRpm;
  c->task.low_speed_rad_per_s = t.Number("low_speed_rpm") * kRpm;
  c->task.accel_end_s = t.Number("accel_end_s");
  c->task.brake_end_s = t.Number("brake_end_s");
  c->task.horizon_s = t.Number("horizon_s");
  t.Finish();

  if (auto s = top.Section("sampling", false)) {
    c->sampling.rate_Hz = s->Number("rate_Hz", c->sampling.rate_Hz);
    s->Finish();
  }
  if (auto w = top.Section("windows", false)) {
    c->windows.mid_start_s = w->Number("mid_start_s", c->windows.mid_start_s);
    c->windows.mid_end_s = w->Number("mid_end_s", c->windows.mid_end_s);
    c->windows.steady_start_s = w->Number("steady_start_s", c->windows.steady_start_s);
    w->Finish();
  }
}

void ReadTermsAndNumerics(MapReader& top, Config* c) {
  if (auto m = top.Section("terms", false)) {
    auto& t = c->terms;
    t.tvms = m->Bool("tvms", t.tvms);
    t.stiffness_floor = m->Bool("stiffness_floor", t.stiffness_floor);
    t.transmission_error = m->Bool("transmission_error", t.transmission_error);
    t.backlash = m->Bool("backlash", t.backlash);
    t.contact_damping = m->Bool("contact_damping", t.contact_damping);
    t.speed_resistance = m->Bool("speed_resistance", t.speed_resistance);
    m->Finish();
  }
  if (auto m = top.Section("numerics", false)) {
    auto& n = c->numerics;
    n.integrator = m->Choice("integrator", {"cvode", "rk4"}, n.integrator == IntegratorKind::kRk4 ? "rk4" : "cvode") == "rk4"
                       ? IntegratorKind::kRk4
                       : IntegratorKind::kCvode;
    n.method = m->Choice("method", {"adams", "bdf"}, n.method == CvodeMethod::kBdf ? "bdf" : "adams") == "bdf"
                   ? CvodeMethod::kBdf
                   : CvodeMethod::kAdams;
    n.rtol = m->Number("rtol", n.rtol);
    n.atol_x_m = m->Number("atol_x_um", n.atol_x_m * 1e6) * 1e-6;
    n.atol_v_m_per_s = m->Number("atol_v_m_per_s", n.atol_v_m_per_s);
    n.atol_theta_rad = m->Number("atol_theta_rad", n.atol_theta_rad);
    n.atol_omega_rad_per_s = m->Number("atol_omega_rad_per_s", n.atol_omega_rad_per_s);
    n.max_step_s = m->Number("max_step_s", n.max_step_s);
    n.max_steps = m->Integer("max_steps", n.max_steps);
    n.zoh_split = m->Bool("zoh_split", n.zoh_split);
    n.rk4_step_s = m->Number("rk4_step_s", n.rk4_step_s);
    n.event_time_tol_s = m->Number("event_time_tol_s", n.event_time_tol_s);
    n.chatter_window_s = m->Number("chatter_window_s", n.chatter_window_s);
    n.chatter_max_events = static_cast<int>(m->Integer("chatter_max_events", n.chatter_max_events));
    n.max_events = m->Integer("max_events", n.max_events);
    m->Finish();
  }
  if (auto m = top.Section("check", false)) {
    c->check.tighten_factor = m->Number("tighten_factor", c->check.tighten_factor);
    c->check.rel_threshold = m->Number("rel_threshold", c->check.rel_threshold);
    m->Finish();
  }
  if (auto m = top.Section("output", false)) {
    c->output.format = m->Choice("format", {"h5", "csv"}, "h5") == "csv" ? TraceFormat::kCsv : TraceFormat::kH5;
    m->Finish();
  }
}

void ReadLearning(MapReader& top, Config* c) {
  auto m = top.Section("learning", false);
  if (!m) return;
  auto& l = c->learning;
  l.trials = static_cast<int>(m->Integer("trials", l.trials));
  l.q_f = m->Number("q_f", l.q_f);
  l.gamma0 = m->Number("gamma0", l.gamma0);
  l.gamma_up = m->Number("gamma_up", l.gamma_up);
  l.gamma_max = m->Number("gamma_max", l.gamma_max);
  l.gamma_down = m->Number("gamma_down", l.gamma_down);
  l.window_start_s = m->Number("window_start_s", l.window_start_s);
  l.window_end_s = m->Number("window_end_s", l.window_end_s);
  l.window_ramp_s = m->Number("window_ramp_s", l.window_ramp_s);
  l.cutoff_Hz = m->Number("cutoff_Hz", l.cutoff_Hz);
  l.u_min_kN = m->Number("u_min_kN", l.u_min_kN);
  l.u_max_kN = m->Number("u_max_kN", l.u_max_kN);
  l.du_max_kN = m->Number("du_max_kN", l.du_max_kN);
  l.accept_loss_pp = m->Number("accept_loss_pp", l.accept_loss_pp);
  l.accept_reengagements = m->Integer("accept_reengagements", l.accept_reengagements);
  l.accept_peak_ratio = m->Number("accept_peak_ratio", l.accept_peak_ratio);
  l.noise_um = m->Number("noise_um", l.noise_um);
  const long seed = m->Integer("noise_seed", static_cast<long>(l.noise_seed));
  if (seed < 0) top.ctx()->Fail(Invalid{"learning.noise_seed", "must be >= 0"});
  l.noise_seed = static_cast<std::uint64_t>(seed);
  l.selection_rms_fraction = m->Number("selection_rms_fraction", l.selection_rms_fraction);
  l.rollback = m->Bool("rollback", l.rollback);
  m->Finish();
}

void ReadPerturb(MapReader& top, Config* c) {
  auto m = top.Section("perturb", false);
  if (!m) return;
  auto& p = c->perturb;
  p.sigma_stiffness = m->Number("sigma_stiffness", p.sigma_stiffness);
  p.sigma_speed = m->Number("sigma_speed", p.sigma_speed);
  p.sigma_resistance = m->Number("sigma_resistance", p.sigma_resistance);
  p.sigma_backlash = m->Number("sigma_backlash", p.sigma_backlash);
  p.sigma_damping = m->Number("sigma_damping", p.sigma_damping);
  p.sigma_load = m->Number("sigma_load", p.sigma_load);
  p.sigma_te = m->Number("sigma_te", p.sigma_te);
  p.sigma_inertia_pinion = m->Number("sigma_inertia_pinion", p.sigma_inertia_pinion);
  p.sigma_inertia_gear = m->Number("sigma_inertia_gear", p.sigma_inertia_gear);
  p.noise_scale_um = m->Number("noise_scale_um", p.noise_scale_um);
  p.factor_floor = m->Number("factor_floor", p.factor_floor);
  const long seed = m->Integer("seed", static_cast<long>(p.seed));
  if (seed < 0) top.ctx()->Fail(Invalid{"perturb.seed", "must be >= 0"});
  p.seed = static_cast<std::uint64_t>(seed);
  m->Finish();
}

void ReadCompare(MapReader& top, Config* c) {
  auto m = top.Section("compare", false);
  if (!m) return;
  auto& p = c->compare;
  p.accel_bound_rad_per_s2 = m->Number("accel_bound_rad_per_s2", p.accel_bound_rad_per_s2);
  p.pid_kp = m->Number("pid_kp", p.pid_kp);
  p.pid_ki = m->Number("pid_ki", p.pid_ki);
  p.pid_kd = m->Number("pid_kd", p.pid_kd);
  p.ipid_kp = m->Number("ipid_kp", p.ipid_kp);
  p.ipid_ki = m->Number("ipid_ki", p.ipid_ki);
  p.ipid_kd = m->Number("ipid_kd", p.ipid_kd);
  m->Finish();
}

Config Parse(const YAML::Node& root, const std::string& source) {
  Context ctx{source, {}};
  if (!root.IsDefined() || root.IsNull()) ctx.Fail(YAML::Mark(), "(top level)", "the config is empty");
  Config c;
  c.source = source;
  MapReader top(&ctx, root, "");
  ReadGear(top, &c);
  ReadTask(top, &c);
  ReadTermsAndNumerics(top, &c);
  ReadLearning(top, &c);
  ReadPerturb(top, &c);
  ReadCompare(top, &c);
  top.Finish();
  // cross-field validation, pointed at the key that carries the problem
  if (auto bad = c.gear.Check()) ctx.Fail(*bad);
  if (auto bad = c.task.Check()) ctx.Fail(*bad);
  if (auto bad = c.sampling.Check(c.task)) ctx.Fail(*bad);
  if (auto bad = c.windows.Check(c.task)) ctx.Fail(*bad);
  if (auto bad = c.numerics.Check(c.sampling)) ctx.Fail(*bad);
  if (auto bad = c.check.Check()) ctx.Fail(*bad);
  if (auto bad = c.learning.Check(c.task)) ctx.Fail(*bad);
  if (auto bad = c.perturb.Check()) ctx.Fail(*bad);
  if (auto bad = c.compare.Check()) ctx.Fail(*bad);
  return c;
}

}  // namespace

Config LoadConfigFromString(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream os;
    os << source << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": (syntax): " << e.msg;
    throw ConfigError(os.str());
  }
  return Parse(root, source);
}

Config LoadConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ":1:1: (file): cannot open the config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return LoadConfigFromString(ss.str(), path);
}

std::string ToYaml(const Config& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  const auto& g = c.gear;
  e << YAML::BeginMap;
  e << YAML::Key << "gear" << YAML::Value << YAML::BeginMap
    << YAML::Key << "module_mm" << YAML::Value << g.module_m * 1e3
    << YAML::Key << "teeth_pinion" << YAML::Value << g.teeth_pinion
    << YAML::Key << "teeth_gear" << YAML::Value << g.teeth_gear
    << YAML::Key << "pressure_angle_deg" << YAML::Value << g.pressure_angle_rad * 180.0 / kPi
    << YAML::Key << "inertia_pinion_kg_m2" << YAML::Value << g.inertia_pinion_kg_m2
    << YAML::Key << "inertia_gear_kg_m2" << YAML::Value << g.inertia_gear_kg_m2 << YAML::EndMap;
  e << YAML::Key << "stiffness" << YAML::Value << YAML::BeginMap
    << YAML::Key << "mean_N_per_m" << YAML::Value << g.mesh_stiffness_N_per_m
    << YAML::Key << "min_ratio" << YAML::Value << g.stiffness_floor_ratio
    << YAML::Key << "harmonics" << YAML::Value << YAML::BeginSeq;
  for (const auto& h : g.harmonics)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "order" << YAML::Value << h.order
      << YAML::Key << "amplitude_ratio" << YAML::Value << h.amplitude_N_per_m / g.mesh_stiffness_N_per_m
      << YAML::Key << "phase_rad" << YAML::Value << h.phase_rad << YAML::EndMap;
  e << YAML::EndSeq << YAML::EndMap;
  e << YAML::Key << "transmission_error" << YAML::Value << YAML::BeginMap
    << YAML::Key << "amplitude_um" << YAML::Value << g.te_amplitude_m * 1e6 << YAML::EndMap;
  e << YAML::Key << "contact" << YAML::Value << YAML::BeginMap
    << YAML::Key << "law" << YAML::Value << (g.contact_law == ContactLaw::kLinear ? "linear" : "unilateral")
    << YAML::Key << "half_backlash_um" << YAML::Value << g.half_backlash_m * 1e6
    << YAML::Key << "damping_N_s_per_m" << YAML::Value << g.contact_damping_N_s_per_m
    << YAML::Key << "separated_damping_N_s_per_m" << YAML::Value << g.separated_damping_N_s_per_m
    << YAML::EndMap;
  e << YAML::Key << "load" << YAML::Value << YAML::BeginMap
    << YAML::Key << "static_N" << YAML::Value << g.static_load_N
    << YAML::Key << "speed_linear_N_s_per_rad" << YAML::Value << g.speed_linear_N_s_per_rad
    << YAML::Key << "speed_quadratic_N_s2_per_rad2" << YAML::Value << g.speed_quadratic_N_s2_per_rad2
    << YAML::EndMap;
  const auto& t = c.task;
  e << YAML::Key << "task" << YAML::Value << YAML::BeginMap
    << YAML::Key << "high_speed_rpm" << YAML::Value << t.high_speed_rad_per_s / kRpm
    << YAML::Key << "low_speed_rpm" << YAML::Value << t.low_speed_rad_per_s / kRpm
    << YAML::Key << "accel_end_s" << YAML::Value << t.accel_end_s
    << YAML::Key << "brake_end_s" << YAML::Value << t.brake_end_s
    << YAML::Key << "horizon_s" << YAML::Value << t.horizon_s << YAML::EndMap;
  e << YAML::Key << "sampling" << YAML::Value << YAML::BeginMap
    << YAML::Key << "rate_Hz" << YAML::Value << c.sampling.rate_Hz << YAML::EndMap;
  e << YAML::Key << "windows" << YAML::Value << YAML::BeginMap
    << YAML::Key << "mid_start_s" << YAML::Value << c.windows.mid_start_s
    << YAML::Key << "mid_end_s" << YAML::Value << c.windows.mid_end_s
    << YAML::Key << "steady_start_s" << YAML::Value << c.windows.steady_start_s << YAML::EndMap;
  const auto& m = c.terms;
  e << YAML::Key << "terms" << YAML::Value << YAML::BeginMap
    << YAML::Key << "tvms" << YAML::Value << m.tvms
    << YAML::Key << "stiffness_floor" << YAML::Value << m.stiffness_floor
    << YAML::Key << "transmission_error" << YAML::Value << m.transmission_error
    << YAML::Key << "backlash" << YAML::Value << m.backlash
    << YAML::Key << "contact_damping" << YAML::Value << m.contact_damping
    << YAML::Key << "speed_resistance" << YAML::Value << m.speed_resistance << YAML::EndMap;
  const auto& n = c.numerics;
  e << YAML::Key << "numerics" << YAML::Value << YAML::BeginMap
    << YAML::Key << "integrator" << YAML::Value << (n.integrator == IntegratorKind::kRk4 ? "rk4" : "cvode")
    << YAML::Key << "method" << YAML::Value << (n.method == CvodeMethod::kBdf ? "bdf" : "adams")
    << YAML::Key << "rtol" << YAML::Value << n.rtol
    << YAML::Key << "atol_x_um" << YAML::Value << n.atol_x_m * 1e6
    << YAML::Key << "atol_v_m_per_s" << YAML::Value << n.atol_v_m_per_s
    << YAML::Key << "atol_theta_rad" << YAML::Value << n.atol_theta_rad
    << YAML::Key << "atol_omega_rad_per_s" << YAML::Value << n.atol_omega_rad_per_s
    << YAML::Key << "max_step_s" << YAML::Value << n.max_step_s
    << YAML::Key << "max_steps" << YAML::Value << n.max_steps
    << YAML::Key << "zoh_split" << YAML::Value << n.zoh_split
    << YAML::Key << "rk4_step_s" << YAML::Value << n.rk4_step_s
    << YAML::Key << "event_time_tol_s" << YAML::Value << n.event_time_tol_s
    << YAML::Key << "chatter_window_s" << YAML::Value << n.chatter_window_s
    << YAML::Key << "chatter_max_events" << YAML::Value << n.chatter_max_events
    << YAML::Key << "max_events" << YAML::Value << n.max_events << YAML::EndMap;
  e << YAML::Key << "check" << YAML::Value << YAML::BeginMap
    << YAML::Key << "tighten_factor" << YAML::Value << c.check.tighten_factor
    << YAML::Key << "rel_threshold" << YAML::Value << c.check.rel_threshold << YAML::EndMap;
  e << YAML::Key << "output" << YAML::Value << YAML::BeginMap
    << YAML::Key << "format" << YAML::Value << (c.output.format == TraceFormat::kCsv ? "csv" : "h5")
    << YAML::EndMap;
  const auto& l = c.learning;
  e << YAML::Key << "learning" << YAML::Value << YAML::BeginMap
    << YAML::Key << "trials" << YAML::Value << l.trials
    << YAML::Key << "q_f" << YAML::Value << l.q_f
    << YAML::Key << "gamma0" << YAML::Value << l.gamma0
    << YAML::Key << "gamma_up" << YAML::Value << l.gamma_up
    << YAML::Key << "gamma_max" << YAML::Value << l.gamma_max
    << YAML::Key << "gamma_down" << YAML::Value << l.gamma_down
    << YAML::Key << "window_start_s" << YAML::Value << l.window_start_s
    << YAML::Key << "window_end_s" << YAML::Value << l.window_end_s
    << YAML::Key << "window_ramp_s" << YAML::Value << l.window_ramp_s
    << YAML::Key << "cutoff_Hz" << YAML::Value << l.cutoff_Hz
    << YAML::Key << "u_min_kN" << YAML::Value << l.u_min_kN
    << YAML::Key << "u_max_kN" << YAML::Value << l.u_max_kN
    << YAML::Key << "du_max_kN" << YAML::Value << l.du_max_kN
    << YAML::Key << "accept_loss_pp" << YAML::Value << l.accept_loss_pp
    << YAML::Key << "accept_reengagements" << YAML::Value << l.accept_reengagements
    << YAML::Key << "accept_peak_ratio" << YAML::Value << l.accept_peak_ratio
    << YAML::Key << "noise_um" << YAML::Value << l.noise_um
    << YAML::Key << "noise_seed" << YAML::Value << static_cast<long>(l.noise_seed)
    << YAML::Key << "selection_rms_fraction" << YAML::Value << l.selection_rms_fraction
    << YAML::Key << "rollback" << YAML::Value << l.rollback << YAML::EndMap;
  const auto& p = c.perturb;
  e << YAML::Key << "perturb" << YAML::Value << YAML::BeginMap
    << YAML::Key << "sigma_stiffness" << YAML::Value << p.sigma_stiffness
    << YAML::Key << "sigma_speed" << YAML::Value << p.sigma_speed
    << YAML::Key << "sigma_resistance" << YAML::Value << p.sigma_resistance
    << YAML::Key << "sigma_backlash" << YAML::Value << p.sigma_backlash
    << YAML::Key << "sigma_damping" << YAML::Value << p.sigma_damping
    << YAML::Key << "sigma_load" << YAML::Value << p.sigma_load
    << YAML::Key << "sigma_te" << YAML::Value << p.sigma_te
    << YAML::Key << "sigma_inertia_pinion" << YAML::Value << p.sigma_inertia_pinion
    << YAML::Key << "sigma_inertia_gear" << YAML::Value << p.sigma_inertia_gear
    << YAML::Key << "noise_scale_um" << YAML::Value << p.noise_scale_um
    << YAML::Key << "factor_floor" << YAML::Value << p.factor_floor
    << YAML::Key << "seed" << YAML::Value << static_cast<long>(p.seed) << YAML::EndMap;
  const auto& q = c.compare;
  e << YAML::Key << "compare" << YAML::Value << YAML::BeginMap
    << YAML::Key << "accel_bound_rad_per_s2" << YAML::Value << q.accel_bound_rad_per_s2
    << YAML::Key << "pid_kp" << YAML::Value << q.pid_kp << YAML::Key << "pid_ki" << YAML::Value << q.pid_ki
    << YAML::Key << "pid_kd" << YAML::Value << q.pid_kd << YAML::Key << "ipid_kp" << YAML::Value << q.ipid_kp
    << YAML::Key << "ipid_ki" << YAML::Value << q.ipid_ki << YAML::Key << "ipid_kd" << YAML::Value << q.ipid_kd
    << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::optional<Invalid> PerturbOptions::Check() const {
  const std::pair<const char*, double> sigmas[] = {
      {"perturb.sigma_stiffness", sigma_stiffness}, {"perturb.sigma_speed", sigma_speed},
      {"perturb.sigma_resistance", sigma_resistance}, {"perturb.sigma_backlash", sigma_backlash},
      {"perturb.sigma_damping", sigma_damping}, {"perturb.sigma_load", sigma_load},
      {"perturb.sigma_te", sigma_te}, {"perturb.sigma_inertia_pinion", sigma_inertia_pinion},
      {"perturb.sigma_inertia_gear", sigma_inertia_gear}, {"perturb.noise_scale_um", noise_scale_um}};
  for (const auto& [key, v] : sigmas)
    if (!(v >= 0.0)) return Invalid{key, "must be >= 0"};
  if (!(factor_floor > 0.0 && factor_floor <= 1.0)) return Invalid{"perturb.factor_floor", "must lie in (0, 1]"};
  return std::nullopt;
}

std::optional<Invalid> CompareOptions::Check() const {
  if (!(accel_bound_rad_per_s2 > 0.0)) return Invalid{"compare.accel_bound_rad_per_s2", "must be positive"};
  const std::pair<const char*, double> gains[] = {{"compare.pid_kp", pid_kp},   {"compare.pid_ki", pid_ki},
                                                  {"compare.pid_kd", pid_kd},   {"compare.ipid_kp", ipid_kp},
                                                  {"compare.ipid_ki", ipid_ki}, {"compare.ipid_kd", ipid_kd}};
  for (const auto& [key, v] : gains)
    if (!(v >= 0.0)) return Invalid{key, "gains must be >= 0 (the sign convention is fixed: e = -DTE)"};
  return std::nullopt;
}

std::string ConfigHash(const Config& c) {
  const std::string s = ToYaml(c);
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace gearilc
