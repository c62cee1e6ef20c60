"""gearsim from Python: configs, trials, the learning run, the ablation, the comparison and a
perturbation case, with the CLI's numbers.

    import gearsim
    cfg = gearsim.load_config("configs/nominal.yaml")
    cfg["contact.half_backlash_um"]              # 150.0, in the file's units
    r = gearsim.simulate(cfg.with_(**{"contact.damping_N_s_per_m": 5000}))
    r.trace["x_rel_m"]                           # NumPy array, SI units (see Result)
    run = gearsim.run(cfg)                       # the summary.json of `gearsim run`, as a dict
    run["selected"]["tradeoff"]

Units: every trace array is in SI units, its unit in its name (x_rel_m, F_mesh_N, ...);
config keys are read and set in the file's units (docs/config.md)."""

import json
import os
import re
import warnings

import numpy as np

from . import _core
from ._core import learner  # noqa: F401  the plant-independent CF-ILC: learner.Supervisor, lowpass, window, ...

__version__ = _core.version


class ConfigError(ValueError):
    """A bad config: the loader's one-line message, with file, line, column and key (line and
    column are None where there is no position: a key not in the file, a dict's key)."""

    def __init__(self, message):
        super().__init__(message)
        self.message = message
        self.file = self.line = self.column = self.key = None
        m = re.match(r"^(.*?):(\d+):(\d+): ([^:]+): ", message)
        if m:
            self.file, self.line, self.column, self.key = m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)
            return
        m = re.match(r"^--set ([^=]+)=", message)
        if m:
            self.key = m.group(1)
            return
        m = re.match(r"^(.*?): ([A-Za-z_][A-Za-z0-9_.\[\]]*)(?: \(not in the file[^)]*\))?: ", message)
        if m:
            self.file, self.key = m.group(1), m.group(2)


def _python_words(message):
    """The loader speaks of --set KEY=VALUE; a Python caller gave a keyword: say it so, with the
    suggestion as a whole key path ("contact.damping_N_s_per_m", not "damping_N_s_per_m")."""
    m = re.match(r"^--set ([A-Za-z_][A-Za-z0-9_.\[\]]*)=(.*?): (.*)$", message, re.S)
    if not m:
        return message
    key, value, rest = m.groups()
    section = key.rsplit(".", 1)[0] + "." if "." in key else ""
    rest = re.sub(r"did you mean '([^']+)'\?", lambda s: f'did you mean "{section}{s.group(1)}"?', rest)
    return f'keyword "{key}" (= {value}): {rest}'


def _translate(call, *args):
    try:
        return call(*args)
    except _core.ConfigErrorBase as e:
        err = ConfigError(_python_words(str(e)))
        if err.key is None:  # the keyword's key path
            m = re.match(r'^keyword "([^"]+)"', err.message)
            err.key = m.group(1) if m else None
        raise err from None


class PlausibilityWarning(UserWarning):
    """A config that loads but describes no real gear pair (a mesh frequency, damping ratio or
    deflection past what gears have: docs/config.md, "Plausibility checks"), as the CLI warns."""


class Config:
    """A validated config. cfg["key.path"] reads a numeric key in the file's units;
    cfg.with_(**{"key.path": value}) is a new config with --set-style overrides. A config
    implausible for a gear pair warns (PlausibilityWarning), as the CLI does; the
    warnings module turns that into an error where wanted (the CLI's --strict)."""

    def __init__(self, core, loader, sets):
        self._core, self._loader, self._sets = core, loader, list(sets)
        for key, message in _core.plausibility(core):
            warnings.warn(f"{key}: {message}", PlausibilityWarning, stacklevel=3)

    def __getitem__(self, key):
        return self._core.value(key)

    def __getattr__(self, name):
        # cfg.contact.half_backlash_um: a section, then its key
        if name.startswith("_"):
            raise AttributeError(name)
        return _Section(self, name)

    def with_(self, **overrides):
        sets = self._sets + [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]
        return Config(_translate(self._loader, sets), self._loader, sets)

    def yaml(self):
        """The resolved config as YAML (every key, defaults filled in)."""
        return self._core.yaml()

    @property
    def hash(self):
        return self._core.hash()

    @property
    def overrides(self):
        return list(self._sets)

    def __repr__(self):
        return f"gearsim.Config({self._core.source!r}, overrides={self._sets!r}, hash={self.hash})"


class _Section:
    """cfg.contact: the keys below a path, as attributes."""

    def __init__(self, cfg, path):
        self._cfg, self._path = cfg, path

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        path = self._path + "." + name
        try:
            return self._cfg._core.value(path)
        except KeyError:
            return _Section(self._cfg, path)

    def __repr__(self):
        return f"gearsim config section {self._path!r}"


def _plain(v):
    # NumPy scalars and arrays as the Python numbers, bools and lists they hold
    if isinstance(v, (np.generic, np.ndarray)):
        return v.item() if v.ndim == 0 else v.tolist()
    return v


def _json_default(v):
    if isinstance(v, (np.generic, np.ndarray)):
        return _plain(v)
    raise TypeError(f"{v!r} ({type(v).__name__}) is not a config value")


def _yaml_value(v):
    v = _plain(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (int, str)):
        return str(v)
    return json.dumps(v, default=_json_default)  # lists and dicts: JSON is YAML


def load_config(source=None, **overrides):
    """A config from a path, a dict, YAML text, or (None) the built-in nominal case.
    Keyword overrides use the key table's paths: load_config(p, **{"task.horizon_s": 3});
    values are Python or NumPy numbers, bools, strings, lists and dicts."""
    sets = [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]
    if source is None:
        loader = lambda s: _core.load_nominal(s)
    elif isinstance(source, dict):
        text = json.dumps(source)
        loader = lambda s: _core.load_text(text, "(dict)", s)
    elif isinstance(source, (str, os.PathLike)) and os.path.exists(os.fspath(source)):
        path = os.fspath(source)
        loader = lambda s: _core.load_path(path, s)
    elif isinstance(source, str) and ("\n" in source or ":" in source):
        loader = lambda s: _core.load_text(source, "(text)", s)
    else:
        loader = lambda s: _core.load_path(os.fspath(source), s)
    return Config(_translate(loader, sets), loader, sets)


class Result:
    """One trial: trace (dict of NumPy arrays, SI units in the names, on the sampling grid;
    units: the unit of each), events (list of dicts: t_s, kind, flank,
    approach_velocity_m_per_s, impact_energy_J; mesh in a drivetrain), metrics (dict, summary.json's names) and
    solver (dict of the integrator's counters)."""

    # the unit of every flat signal, from the C++ signal table (UDUNITS: "m s-1")
    units = {row["key"]: row["unit"] for row in _core.signals() if row["scope"] == "trace"}
    # a drivetrain's trace adds these: dicts by name, each signal's unit in its name's suffix
    drivetrain_units = {"meshes": "mesh name -> its signals (x_rel_m, F_mesh_N, I_c, ...)",
                        "bodies": "body name -> theta_rad, omega_rad_per_s (x_m, y_m on a bearing)",
                        "shafts": "shaft name -> torque_N_m"}

    def __init__(self, raw):
        self.trace = raw["trace"]
        if "meshes" in self.trace:
            self.units = {**Result.units, **Result.drivetrain_units}
        self.events = raw["events"]
        self.metrics = json.loads(raw["metrics_json"])
        self.solver = json.loads(raw["solver_json"])

    def __repr__(self):
        return (f"gearsim.Result({len(self.trace['t_s'])} samples, {len(self.events)} events, "
                f"dte_ac_rms_um={self.metrics['dte_ac_rms_um']:.4f})")


def signals():
    """Every trace signal gearsim writes, from its one C++ table: a list of dicts with scope
    ("trace", "mesh", "body", "shaft"), name (the HDF5 dataset), key (the CSV column and the
    key of Result.trace, its unit as a suffix), unit (UDUNITS), long_name and optional (absent
    when the model has no such DOF: a body's x, y without a bearing)."""
    return _core.signals()


def _as_config(cfg):
    """A Config as given, or what load_config makes of a path, dict or YAML text (None: the nominal)."""
    return cfg if isinstance(cfg, Config) else load_config(cfg)


def simulate(cfg, u_kN=None, integrator="cvode", controller=None, inputs=None):
    """One trial of cfg with the held line-of-action input u_kN (kN, one value per grid
    sample; None: uncontrolled), integrated by "cvode" or "rk4". The GIL is released while
    it runs. u_kN of another length than the grid (task.horizon_s x sampling.rate_Hz + 1),
    or with a NaN or inf, raises ValueError before the trial, with or without a controller.

    controller: an online feedback law in the force channel, called at every grid sample as
    controller(k, t_s, x_rel_m, v_rel_m_per_s, theta_avg_rad, omega_avg_rad_per_s) and
    returning a force in N, added to u_kN (held over the sample). It runs in Python at the
    sampling rate (20001 calls for the nominal trial): expect seconds, not milliseconds. A
    return that is not a number (float, int, NumPy scalar) raises TypeError naming it; NaN or
    inf raises ValueError.

    inputs: for a drivetrain with an actuators section, {actuator name: command} instead of
    u_kN, each command on the grid in its actuator's unit (kN on a line of action, N m on a
    body) and through its control.actuators dynamics, as `gearsim run` drives a channel; an
    actuator not named stays 0 (the rig's next_input.csv columns, run as the rig would)."""
    cfg = _as_config(cfg)
    return Result(_core.simulate(cfg._core, u_kN, integrator, controller, inputs))


def learner_options(cfg):
    """The config's learner settings as a gearsim.learner.Options."""
    cfg = _as_config(cfg)
    return _core.learner_options(cfg._core)


def derived(cfg):
    """Derived quantities of the config's gear: G_yu_kN_per_um, x_bias_m, natural_frequency_Hz, m_eq_kg."""
    cfg = _as_config(cfg)
    return _core.derived(cfg._core)


class Summary(dict):
    """A summary.json as a dict, its top-level keys also as attributes (s.trials, s.selected);
    a run's s.tradeoff is the trade-off trial's scores and metrics (s["selected"]["tradeoff"])."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    @property
    def tradeoff(self):
        return self["selected"]["tradeoff"]


def _summary(text):
    return Summary(json.loads(text))


def run(cfg):
    """The CF-ILC learning run: the summary.json of `gearsim run` (a Summary)."""
    cfg = _as_config(cfg)
    return _summary(_core.run_json(cfg._core))


def ablate(cfg):
    """The Table 2 ablation: the summary.json of `gearsim ablate` (a Summary)."""
    cfg = _as_config(cfg)
    return _summary(_core.ablate_json(cfg._core))


def compare(cfg):
    """No control, the two PIDs and CF-ILC: the summary.json of `gearsim compare` (a Summary)."""
    cfg = _as_config(cfg)
    return _summary(_core.compare_json(cfg._core))


def perturb_case(cfg, seed, i):
    """Case i of the perturbation batch with this seed: its record as the batch journals it."""
    cfg = _as_config(cfg)
    return _summary(_core.perturb_case_json(cfg._core, int(seed), int(i)))


__all__ = ["ConfigError", "Config", "Result", "Summary", "learner", "learner_options", "derived", "load_config",
           "simulate", "signals", "run", "ablate", "compare", "perturb_case",
           "__version__"]
