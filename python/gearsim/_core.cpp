// gearsim._core: the library behind `import gearsim` (pybind11). Configs are the loader's
// Config, validated with the same messages; a simulation releases the GIL and hands its
// trace back as NumPy arrays that own the trace's vectors (no copy); the summaries of run,
// ablate, compare and a perturbation case are the CLI's JSON, so their numbers are the same.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "gearilc/io/config.hpp"
#include "gearilc/io/keys.hpp"
#include "gearilc/io/nominal.hpp"
#include "gearilc/experiments/ablate.hpp"
#include "gearilc/experiments/compare.hpp"
#include "gearilc/experiments/multichannel.hpp"
#include "gearilc/experiments/learning.hpp"
#include "gearilc/experiments/perturb.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/signals.hpp"
#include "gearilc/io/batch_folder.hpp"
#include "gearilc/io/summary_json.hpp"
#include "gearilc/learner.hpp"
#include "gearilc/model/plausibility.hpp"
#include "gearilc/version.hpp"

namespace py = pybind11;
using namespace gearilc;

namespace {

// a vector moved into a NumPy array that owns it
template <class T>
py::array_t<T> Owned(std::vector<T>&& v) {
  auto* p = new std::vector<T>(std::move(v));
  py::capsule owner(p, [](void* q) { delete static_cast<std::vector<T>*>(q); });
  return py::array_t<T>({p->size()}, {sizeof(T)}, p->data(), owner);
}

io::Invocation Python(const std::string& command) { return io::Invocation{command, {"python", "gearsim." + command}}; }

// a value for a message: its repr, cut short
std::string Shown(const py::handle& v) {
  std::string r;
  try {
    r = py::repr(v).cast<std::string>();
  } catch (const py::error_already_set&) {
    r = "<unprintable>";
  }
  if (r.size() > 80) r = r.substr(0, 77) + "...";
  return r + " (" + std::string(py::str(py::type::handle_of(v).attr("__name__"))) + ")";
}

// a non-finite float as Python prints it
std::string PyName(double v) { return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf"; }

// a Python callable as the online controller: f(k, t_s, x_rel_m, v_rel_m_per_s, theta_avg_rad,
// omega_avg_rad_per_s) -> the force added at sample k, N; called with the GIL held. A return
// that is not a number raises TypeError, a non-finite one ValueError, both naming it
class PythonController : public OnlineController {
 public:
  PythonController(py::function f, std::vector<double> u_kN) : f_(std::move(f)), u_(std::move(u_kN)) {}
  void Reset() override {}
  void Act(long k, double t, const MeshState& x, HeldInput* held) override {
    py::gil_scoped_acquire hold;
    const py::object r = f_(k, t, x.x_rel_m, x.v_rel_m_per_s, x.theta_avg_rad, x.omega_avg_rad_per_s);
    // float, int, bool, NumPy scalars: what float() takes by __float__ or __index__, not a str
    const double fb = PyFloat_AsDouble(r.ptr());
    if (fb == -1.0 && PyErr_Occurred()) {
      const bool too_big = PyErr_ExceptionMatches(PyExc_OverflowError);
      PyErr_Clear();
      if (too_big)
        throw py::value_error("controller returned " + Shown(r) + " at sample k=" + std::to_string(k) +
                              ": too large for a float");
      throw py::type_error("controller returned " + Shown(r) + " at sample k=" + std::to_string(k) +
                           ": expected a float, the force in N");
    }
    if (!std::isfinite(fb))
      throw py::value_error("controller returned " + PyName(fb) + " at sample k=" + std::to_string(k) +
                            ": expected a finite force in N");
    const double learned = u_.empty() ? 0.0 : 1000.0 * u_[static_cast<std::size_t>(k)];
    held->F_c_N = learned + fb;
    held->a_extra_rad_per_s2 = 0.0;
  }

 private:
  py::function f_;
  std::vector<double> u_;
};

// one owner's signals as NumPy arrays in the table's order; the plain ones hand over their
// memory, so the derived views (a scale, a stand-in) are made first
template <class Owner>
py::dict SignalDict(Owner& o, const std::vector<Signal<Owner>>& table, std::size_t n) {
  std::vector<py::object> values(table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& s = table[i];
    if (s.Present(o) && s.real && !s.Plain(o, n)) values[i] = Owned(s.Values(o, n));
  }
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& s = table[i];
    if (!s.Present(o) || values[i]) continue;
    values[i] = s.flag ? py::object(Owned(std::move(o.*s.flag))) : py::object(Owned(std::move(o.*s.real)));
  }
  py::dict d;
  for (std::size_t i = 0; i < table.size(); ++i)
    if (values[i]) d[py::str(table[i].Column())] = values[i];
  return d;
}

// the signal table for Python: scope, HDF5 name, key, unit and long name of each
template <class Owner>
void AddSignalRows(const char* scope, const std::vector<Signal<Owner>>& table, py::list* rows) {
  for (const auto& s : table)
    rows->append(py::dict(py::arg("scope") = scope, py::arg("name") = s.name, py::arg("key") = s.Column(),
                          py::arg("unit") = s.unit, py::arg("long_name") = s.long_name,
                          py::arg("optional") = s.optional));
}

using PyArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// one finite value per grid sample, checked here: with a controller the driver never sees u_kN
std::vector<double> GridSeries(const Config& cfg, const std::string& what, const PyArray& u) {
  if (u.ndim() != 1) throw py::value_error(what + ": expected a 1-D array, got " + std::to_string(u.ndim()) + " dimensions");
  const auto n = static_cast<py::ssize_t>(std::lround(cfg.task.horizon_s * cfg.sampling.rate_Hz)) + 1;
  if (u.size() != n)
    throw py::value_error(what + " has " + std::to_string(u.size()) + " samples, the trial's grid has " +
                          std::to_string(n) + " (task.horizon_s x sampling.rate_Hz + 1)");
  const double* p = u.data();
  for (py::ssize_t k = 0; k < n; ++k)
    if (!std::isfinite(p[k])) throw py::value_error(what + "[" + std::to_string(k) + "] is " + PyName(p[k]));
  return std::vector<double>(p, p + n);
}

py::dict Simulate(const Config& c, const std::optional<PyArray>& u, const std::string& integrator,
                  const std::optional<py::function>& controller, const std::optional<py::dict>& inputs) {
  Config cfg = c;
  if (integrator == "rk4") cfg.numerics.integrator = IntegratorKind::kRk4;
  else if (integrator != "cvode") throw std::invalid_argument("integrator: expected 'cvode' or 'rk4', got '" + integrator + "'");
  TrialInput in;
  if (u) in.u_kN = GridSeries(cfg, "u_kN", *u);
  bool by_actuator = false;
  if (inputs && !inputs->empty()) {
    // each named actuator's command in its unit, through its dynamics, as gearsim run drives a channel
    const auto& d = cfg.drivetrain;
    if (d.actuators.empty()) throw py::value_error("inputs: the config has no actuators section (give u_kN)");
    if (u || controller) throw py::value_error("inputs: give the actuators' inputs alone (no u_kN, no controller)");
    std::vector<int> actuators;
    learner::Signals commands;
    for (const auto& [key, value] : *inputs) {
      const std::string name = py::str(key);
      const int a = d.ActuatorIndex(name);
      if (a < 0) throw py::value_error("inputs: '" + name + "' is not an actuator of the actuators section");
      actuators.push_back(a);
      commands.push_back(GridSeries(cfg, "inputs['" + name + "']", value.cast<PyArray>()));
    }
    in = ActuatorInputs(cfg, actuators, commands);
    by_actuator = true;
  }
  std::unique_ptr<PythonController> ctrl;
  if (controller) {
    ctrl = std::make_unique<PythonController>(*controller, in.u_kN);
    in.u_kN.clear();
    in.controller = ctrl.get();
  }
  TrialOutcome o;
  {
    py::gil_scoped_release free;  // other Python threads run while the trial integrates
    if (by_actuator) {
      RequireValid(cfg);
      const auto plant = MakeSystem(cfg);
      o.name = "python";
      o.result = SimulateTrial(*plant, cfg.sampling, cfg.numerics, in);
      o.metrics = MetricsOf(o.result, cfg);
    } else {
      o = RunTrial(cfg, "python", false, in);
    }
  }
  Trace& t = o.result.trace;
  const std::size_t n = t.size();
  // every signal of integrate/signals.hpp, keyed by its CSV column (the unit in the name); a
  // drivetrain adds every mesh's, body's and shaft's by name (the flat ones: the controlled mesh)
  py::dict trace = SignalDict(t, TraceSignals(), n);
  if (!t.meshes.empty()) {
    py::dict meshes, bodies, shafts;
    for (auto& m : t.meshes) meshes[py::str(m.name)] = SignalDict(m, MeshSignals(), n);
    for (auto& b : t.bodies) bodies[py::str(b.name)] = SignalDict(b, BodySignals(), n);
    for (auto& sh : t.shafts) shafts[py::str(sh.name)] = SignalDict(sh, ShaftSignals(), n);
    trace["meshes"] = meshes;
    trace["bodies"] = bodies;
    trace["shafts"] = shafts;
  }
  py::list events;
  for (const auto& e : o.result.events) {
    py::dict d(py::arg("t_s") = e.t_s, py::arg("kind") = EventKindName(e.kind), py::arg("flank") = e.flank,
               py::arg("approach_velocity_m_per_s") = e.approach_velocity_m_per_s,
               py::arg("impact_energy_J") = e.impact_energy_J);
    if (!t.meshes.empty()) d["mesh"] = t.meshes.at(static_cast<std::size_t>(e.mesh)).name;
    events.append(d);
  }
  py::dict out;
  out["trace"] = trace;
  out["events"] = events;
  out["metrics_json"] = io::MetricsJson(o.metrics).dump();
  out["solver_json"] = io::StatsJson(o.result.stats).dump();
  return out;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "gearsim's C++ core; use the gearsim package";
  m.attr("version") = kVersion;
  m.def("signals", [] {
    py::list rows;
    AddSignalRows("trace", TraceSignals(), &rows);
    AddSignalRows("mesh", MeshSignals(), &rows);
    AddSignalRows("body", BodySignals(), &rows);
    AddSignalRows("shaft", ShaftSignals(), &rows);
    return rows;
  }, "every trace signal (integrate/signals.hpp): scope, HDF5 name, key, unit, long name");
  static py::exception<ConfigError> config_error(m, "ConfigErrorBase", PyExc_ValueError);
  // the rest is pybind11's: std::invalid_argument (a bad value: the learner's feedback,
  // measures, operators) is ValueError, std::logic_error (a call out of order) RuntimeError
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      py::set_error(config_error, e.what());
    } catch (const SolverFailure& e) {
      PyErr_SetString(PyExc_RuntimeError, (std::string("solver failure: ") + e.what()).c_str());
    }
  });
  py::class_<Config>(m, "Config")
      .def("yaml", [](const Config& c) { return ToYaml(c); }, "the resolved config as YAML")
      .def("hash", [](const Config& c) { return ConfigHash(c); })
      .def_property_readonly("source", [](const Config& c) { return c.source; })
      .def("value", [](const Config& c, const std::string& key) {
             const auto v = config::FileValue(c, key);
             if (!v) throw py::key_error(key + ": not a numeric key of this config");
             return *v;
           }, "a numeric key's value in the file's units");
  m.def("load_text", [](const std::string& text, const std::string& source, const std::vector<std::string>& sets) {
    return LoadConfigFromString(text, source, sets);
  });
  m.def("load_path", [](const std::string& path, const std::vector<std::string>& sets) { return LoadConfig(path, sets); });
  m.def("load_nominal", [](const std::vector<std::string>& sets) { return LoadNominalConfig(sets); });
  m.def("simulate", &Simulate, py::arg("config"), py::arg("u_kN") = py::none(), py::arg("integrator") = "cvode",
        py::arg("controller") = py::none(), py::arg("inputs") = py::none());
  m.def("learner_options", [](const Config& c) { return c.learning; }, "the config's learner options");
  m.def("plausibility", [](const Config& c) {
    // the CLI's warnings (model/plausibility.hpp) as (key, message) pairs
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& w : CheckPlausibility(ApplyTerms(c.gear, c.terms), c.task).warnings) out.emplace_back(w.key, w.message);
    return out;
  }, "the plausibility warnings of a config: (key, message) pairs");
  m.def("derived", [](const Config& c) {
    const Derived d = ComputeDerived(ApplyTerms(c.gear, c.terms));
    return py::dict(py::arg("G_yu_kN_per_um") = d.G_yu_kN_per_um, py::arg("x_bias_m") = d.x_bias_m,
                    py::arg("natural_frequency_Hz") = d.natural_frequency_Hz, py::arg("m_eq_kg") = d.equivalent_mass_kg);
  });

  // the learner on its own: plant-independent (learner/), usable with any simulator or rig
  auto L = m.def_submodule("learner", "CF-ILC (Algorithm 1) without a plant: Supervisor, low-pass, window, projections");
  py::class_<learner::Options>(L, "Options")
      .def(py::init<>())
      .def_readwrite("trials", &learner::Options::trials)
      .def_readwrite("q_f", &learner::Options::q_f)
      .def_readwrite("gamma0", &learner::Options::gamma0)
      .def_readwrite("gamma_up", &learner::Options::gamma_up)
      .def_readwrite("gamma_max", &learner::Options::gamma_max)
      .def_readwrite("gamma_down", &learner::Options::gamma_down)
      .def_readwrite("window_start_s", &learner::Options::window_start_s)
      .def_readwrite("window_end_s", &learner::Options::window_end_s)
      .def_readwrite("window_ramp_s", &learner::Options::window_ramp_s)
      .def_readwrite("cutoff_Hz", &learner::Options::cutoff_Hz)
      .def_readwrite("u_min_kN", &learner::Options::u_min_kN)
      .def_readwrite("u_max_kN", &learner::Options::u_max_kN)
      .def_readwrite("du_max_kN", &learner::Options::du_max_kN)
      .def_readwrite("accept_loss_pp", &learner::Options::accept_loss_pp)
      .def_readwrite("accept_reengagements", &learner::Options::accept_reengagements)
      .def_readwrite("accept_peak_ratio", &learner::Options::accept_peak_ratio)
      .def_readwrite("rollback", &learner::Options::rollback)
      .def_readwrite("norollback_judge_last_safe", &learner::Options::norollback_judge_last_safe);
  py::class_<learner::Decision>(L, "Decision")
      .def_readonly("trial", &learner::Decision::trial)
      .def_readonly("gamma_used", &learner::Decision::gamma_used)
      .def_readonly("safe", &learner::Decision::safe)
      .def_readonly("retained", &learner::Decision::retained)
      .def_readonly("failed", &learner::Decision::failed)
      .def_readonly("gamma_next", &learner::Decision::gamma_next)
      .def("__repr__", [](const learner::Decision& d) {
        return "Decision(trial=" + std::to_string(d.trial) + ", safe=" + (d.safe ? "True" : "False") +
               ", retained=" + (d.retained ? "True" : "False") + ")";
      });
  py::class_<learner::Supervisor>(L, "Supervisor")
      .def(py::init([](const learner::Options& o, std::size_t n, double fs, double G_yu) {
             if (auto bad = o.Check()) throw std::invalid_argument(bad->field + ": " + bad->message);
             return learner::Supervisor(learner::UpdateOperators(o, n, fs, G_yu));
           }),
           py::arg("options"), py::arg("n"), py::arg("fs"), py::arg("G_yu_kN_per_um"))
      .def("start", [](learner::Supervisor& s, std::vector<double> y0, double loss, long reeng, double peak) {
             s.Start(std::move(y0), learner::TrialMeasures{loss, reeng, peak});
           }, py::arg("y_um"), py::arg("contact_loss_pct"), py::arg("reengagements"), py::arg("peak_force_kN"))
      .def("propose", [](learner::Supervisor& s) {
             std::vector<double> u = s.Propose();
             return Owned(std::move(u));
           }, "the input to execute next, kN per grid sample")
      .def("report", [](learner::Supervisor& s, std::vector<double> y, double loss, long reeng, double peak) {
             return s.Report(std::move(y), learner::TrialMeasures{loss, reeng, peak});
           }, py::arg("y_um"), py::arg("contact_loss_pct"), py::arg("reengagements"), py::arg("peak_force_kN"))
      .def_property_readonly("gamma", &learner::Supervisor::gamma)
      .def_property_readonly("next_trial", &learner::Supervisor::next_trial);
  // several channels (learner/multichannel.hpp): inputs and records are lists of per-channel
  // and per-mesh sequences; measures a list of (contact_loss_pct, reengagements, peak_force_kN)
  py::class_<learner::MultiDecision>(L, "MultiDecision")
      .def_readonly("trial", &learner::MultiDecision::trial)
      .def_readonly("gamma_used", &learner::MultiDecision::gamma_used)
      .def_readonly("safe", &learner::MultiDecision::safe)
      .def_readonly("retained", &learner::MultiDecision::retained)
      .def_readonly("failed", &learner::MultiDecision::failed)
      .def_readonly("meshes_failed", &learner::MultiDecision::meshes_failed)
      .def_readonly("gamma_next", &learner::MultiDecision::gamma_next)
      .def("__repr__", [](const learner::MultiDecision& d) {
        return "MultiDecision(trial=" + std::to_string(d.trial) + ", safe=" + (d.safe ? "True" : "False") +
               ", retained=" + (d.retained ? "True" : "False") + ")";
      });
  using MeasureTuple = std::tuple<double, long, double>;
  auto measures = [](const std::vector<MeasureTuple>& m) {
    std::vector<learner::TrialMeasures> out;
    for (const auto& [loss, reeng, peak] : m) out.push_back({loss, reeng, peak});
    return out;
  };
  auto owned_rows = [](const learner::Signals& u) {
    py::list rows;
    for (const auto& r : u) rows.append(Owned(std::vector<double>(r)));
    return rows;
  };
  py::class_<learner::MultiSupervisor>(L, "MultiSupervisor")
      .def(py::init([](const learner::Options& o, std::size_t n, double fs, const learner::Matrix& H,
                       const std::vector<std::tuple<double, double, double>>& bounds,
                       const std::vector<int>& feedback_mesh, const std::string& coordination, double regularisation,
                       std::vector<std::string> mesh_names, std::vector<std::string> channel_names) {
             if (auto bad = o.Check()) throw std::invalid_argument(bad->field + ": " + bad->message);
             if (coordination != "parallel" && coordination != "joint")
               throw std::invalid_argument("coordination: must be parallel or joint");
             std::vector<learner::ChannelBounds> b;
             for (const auto& [lo, hi, dv] : bounds) b.push_back({lo, hi, dv});
             return learner::MultiSupervisor(
                 learner::MultiOperators(o, b, feedback_mesh, H,
                                         coordination == "joint" ? learner::Coordination::kJoint
                                                                 : learner::Coordination::kParallel,
                                         regularisation, n, fs),
                 std::move(mesh_names), std::move(channel_names));
           }),
           py::arg("options"), py::arg("n"), py::arg("fs"), py::arg("H"), py::arg("bounds"), py::arg("feedback_mesh"),
           py::arg("coordination") = "parallel", py::arg("regularisation") = 1e-3,
           py::arg("mesh_names") = std::vector<std::string>{}, py::arg("channel_names") = std::vector<std::string>{},
           "H: meshes x channels (um per unit); bounds: (u_min, u_max, du_max) per channel in its unit")
      .def("start", [measures](learner::MultiSupervisor& s, learner::Signals y, const std::vector<MeasureTuple>& m) {
             s.Start(std::move(y), measures(m));
           }, py::arg("y_um"), py::arg("measures"))
      .def("propose", [owned_rows](learner::MultiSupervisor& s) { return owned_rows(s.Propose()); },
           "every channel's input to execute next, in its unit per grid sample")
      .def("report", [measures](learner::MultiSupervisor& s, learner::Signals y, const std::vector<MeasureTuple>& m) {
             return s.Report(std::move(y), measures(m));
           }, py::arg("y_um"), py::arg("measures"))
      .def_property_readonly("G", [](const learner::MultiSupervisor& s) { return s.operators().G; })
      .def_property_readonly("gamma", &learner::MultiSupervisor::gamma)
      .def_property_readonly("next_trial", &learner::MultiSupervisor::next_trial);
  L.def("box_projection", [](const learner::Matrix& Q, std::vector<double> t, std::vector<double> lo,
                             std::vector<double> hi) { return learner::BoxProjection(Q, t, lo, hi); },
        py::arg("Q"), py::arg("target"), py::arg("lo"), py::arg("hi"),
        "the joint projection of one sample: min (v - t)' Q (v - t) over lo <= v <= hi");
  L.def("lowpass", [](std::vector<double> x, double fs, double cutoff_Hz) {
    return Owned(learner::LowPass(x.size(), fs, cutoff_Hz).Apply(x));
  }, py::arg("x"), py::arg("fs"), py::arg("cutoff_Hz"), "Q_lp: the zero-phase brick-wall low-pass of Eq. 20");
  L.def("window", [](std::size_t n, double fs, double start, double end, double ramp) {
    auto w = learner::MakeWindow(n, fs, start, end, ramp);
    std::vector<int> plateau(w.plateau.begin(), w.plateau.end());
    return py::make_tuple(Owned(std::move(w.w)), Owned(std::move(plateau)));
  }, py::arg("n"), py::arg("fs"), py::arg("start_s"), py::arg("end_s"), py::arg("ramp_s"),
     "the raised-cosine learning window w and its plateau P (1 inside)");
  L.def("project_amplitude", [](std::vector<double> u, double lo, double hi) {
    return Owned(learner::ProjectAmplitude(std::move(u), lo, hi));
  }, "Pi_U of Eq. 20");
  L.def("project_increment", [](std::vector<double> u, double dv) {
    return Owned(learner::ProjectIncrement(std::move(u), dv));
  }, "Pi_V of Eq. 20: |u[k] - u[k-1]| <= dv");
  m.def("run_json", [](const Config& c) {
    LearningRun r;
    {
      py::gil_scoped_release free;
      r = RunLearning(c, false);
    }
    return io::RunSummary(Python("run"), c, r).dump();
  });
  m.def("ablate_json", [](const Config& c) {
    std::vector<TrialOutcome> rows;
    {
      py::gil_scoped_release free;
      rows = RunAblation(c, false);
    }
    return io::AblationSummary(Python("ablate"), c, rows).dump();
  });
  m.def("compare_json", [](const Config& c) {
    CompareResult r;
    {
      py::gil_scoped_release free;
      r = RunCompare(c, c.compare);
    }
    return io::CompareSummary(Python("compare"), c, r).dump();
  });
  m.def("perturb_case_json", [](const Config& c, std::uint64_t seed, long i) {
    CaseRecord r;
    {
      py::gil_scoped_release free;
      r = RunCase(c, c.perturb, seed, i);
    }
    return io::CaseToJson(r).dump();
  });
}
