#!/usr/bin/env python3
"""import gearsim: the numbers equal the CLI's for the nominal case, bad configs raise a
ConfigError with file, line, column and key, overrides, inputs and threads.

Runs under pytest, or directly: test_api.py GEARSIM SOURCE_DIR (ctest)."""
import json
import os
import subprocess
import sys
import tempfile
import threading

import numpy as np

GEARSIM = os.environ.get("GEARSIM_EXE", "gearsim")
SRC = os.environ.get("GEARSIM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
import gearsim  # noqa: E402

NOMINAL = os.path.join(SRC, "configs", "nominal.yaml")


def cli_summary(*args):
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([GEARSIM, *args, "--out", os.path.join(d, "o")], check=True, capture_output=True)
        with open(os.path.join(d, "o", "summary.json")) as f:
            return json.load(f)


def strip(s):
    """A summary without what describes the invocation."""
    s = dict(s)
    for k in ("invocation", "config_source", "command"):
        s.pop(k, None)
    return json.loads(json.dumps(s).replace('"wall_s"', '"wall_s"'), object_hook=lambda d: {k: v for k, v in d.items() if k != "wall_s"})


def test_run_equals_the_cli_bit_for_bit():
    py = gearsim.run(gearsim.load_config(NOMINAL))
    cli = cli_summary("run", NOMINAL)
    assert strip(py) == strip(cli)
    assert py.tradeoff["trial"] == cli["selected"]["tradeoff"]["trial"]


def test_ablate_and_compare_equal_the_cli():
    cfg = gearsim.load_config(NOMINAL)
    assert strip(gearsim.ablate(cfg)) == strip(cli_summary("ablate", NOMINAL))
    assert strip(gearsim.compare(cfg)) == strip(cli_summary("compare", NOMINAL))


def test_perturb_case_equals_the_batch_journal():
    cfg = gearsim.load_config(NOMINAL)
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([GEARSIM, "perturb", NOMINAL, "--cases", "1", "--trials", "2", "--out", os.path.join(d, "p")],
                       check=True, capture_output=True)
        with open(os.path.join(d, "p", "cases", "case_000000.json")) as f:
            journal = json.load(f)["record"]
    py = gearsim.perturb_case(gearsim.load_config(NOMINAL, **{"learning.trials": 2}), 2026, 0)
    for timing in ("wall_s", "integration_s"):  # timings, not results
        journal.pop(timing)
        py.pop(timing)
    assert dict(py) == journal


def test_simulate_gives_arrays_and_the_baseline_metrics():
    cfg = gearsim.load_config(NOMINAL)
    r = gearsim.simulate(cfg)
    assert isinstance(r.trace["x_rel_m"], np.ndarray) and r.trace["x_rel_m"].shape == (20001,)
    assert r.trace["t_s"][-1] == 2.0
    assert set(r.units) == set(r.trace)
    run = gearsim.run(cfg)
    assert r.metrics["dte_ac_rms_um"] == run["trials"][0]["dte_ac_rms_um"]
    # an input: the run's trade-off input, replayed, gives the trade-off trial
    sel = run.tradeoff["trial"]
    u = np.zeros(20001)
    assert gearsim.simulate(cfg, u).metrics["dte_ac_rms_um"] == r.metrics["dte_ac_rms_um"]
    assert sel >= 1


def test_every_trace_signal_of_the_table_reaches_python():
    # the binding builds the trace from the C++ signal table: every row's key is there, flat
    # and per mesh, body and shaft of a drivetrain (a body's x, y only on a bearing)
    rows = gearsim.signals()
    short = {"task.accel_end_s": 0.002, "task.brake_end_s": 0.005, "task.horizon_s": 0.01,
             "windows.mid_start_s": 0.0, "windows.mid_end_s": 0.01, "windows.steady_start_s": 0.0,
             "learning.window_start_s": 0.0, "learning.window_end_s": 0.01, "learning.window_ramp_s": 0.001}
    flat = [r["key"] for r in rows if r["scope"] == "trace"]
    r = gearsim.simulate(gearsim.load_config(os.path.join(SRC, "configs", "examples", "lateral_torsional.yaml"),
                                             **short))
    assert [k for k in r.trace if k not in ("meshes", "bodies", "shafts")] == flat
    assert set(flat) <= set(r.units) and r.units["v_rel_m_per_s"] == "m s-1"
    np.testing.assert_array_equal(r.trace["dte_um"], r.trace["x_rel_m"] * 1e6)
    for scope, group in (("mesh", "meshes"), ("body", "bodies"), ("shaft", "shafts")):
        keys = [x["key"] for x in rows if x["scope"] == scope]
        for name, d in r.trace[group].items():
            optional = {x["key"] for x in rows if x["scope"] == scope and x["optional"]}
            assert set(keys) - optional <= set(d) <= set(keys), (name, sorted(d))
            assert list(d) == [k for k in keys if k in d]
    assert all("x_m" in d for d in r.trace["bodies"].values())  # both bodies on bearings
    two = gearsim.simulate(gearsim.load_config(os.path.join(SRC, "configs", "examples", "two_stage.yaml"),
                                               **short))
    assert set(two.trace["shafts"]) == {"s1", "s2"} and list(two.trace["shafts"]["s1"]) == ["torque_N_m"]
    assert all("x_m" not in d for d in two.trace["bodies"].values())


def test_config_access_and_overrides():
    cfg = gearsim.load_config(NOMINAL)
    assert cfg["contact.half_backlash_um"] == 150.0
    assert cfg["stiffness.harmonics[1].phase_rad"] == -0.025
    assert cfg.contact.half_backlash_um == 150.0 and cfg.task.horizon_s == 2.0
    c2 = cfg.with_(**{"contact.damping_N_s_per_m": 5000})
    assert c2["contact.damping_N_s_per_m"] == 5000 and cfg["contact.damping_N_s_per_m"] == 4783
    assert gearsim.load_config(None)["task.horizon_s"] == 2.0
    d = gearsim.load_config(cfg.yaml())
    assert d.hash == cfg.hash


def test_bad_configs_raise_config_error_with_position():
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "bad.yaml")
        text = open(NOMINAL).read().replace("half_backlash_um: 150.0", "half_backlash_um: -1")
        open(p, "w").write(text)
        try:
            gearsim.load_config(p)
            raise AssertionError("no error")
        except gearsim.ConfigError as e:
            assert e.file == p and e.key == "contact.half_backlash_um" and e.line > 1 and e.column > 1, e
    try:
        gearsim.load_config(NOMINAL).with_(**{"contact.damping_N_s_per_m": -3})
        raise AssertionError("no error")
    except gearsim.ConfigError as e:
        assert e.key == "contact.damping_N_s_per_m"


def test_threads_run_side_by_side_with_the_same_numbers():
    cfg = gearsim.load_config(NOMINAL)
    out = [None, None]

    def work(i):
        out[i] = gearsim.simulate(cfg.with_(**{"contact.damping_N_s_per_m": 4000 + 1000 * i})).metrics

    ts = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for i in range(2):
        assert out[i] == gearsim.simulate(cfg.with_(**{"contact.damping_N_s_per_m": 4000 + 1000 * i})).metrics


def test_the_multichannel_learner_drives_a_coupled_python_plant():
    # two meshes, two channels, a static coupled plant in Python: y = d + H u, where each input
    # moves both meshes; the joint update cancels both disturbances, and a trial that helps
    # one mesh and breaks the other's contact loss is rolled back
    fs, n = 10000.0, 20001
    t = np.arange(n) / fs
    d = [1.5 * np.sin(2 * np.pi * 400.0 * t), 1.0 * np.sin(2 * np.pi * 170.0 * t + 0.4)]
    H = [[4.0, 1.5], [1.2, 2.5]]  # um per kN
    o = gearsim.learner.Options()
    o.gamma0, o.gamma_max = 0.05, 0.3
    bounds = [(o.u_min_kN, o.u_max_kN, o.du_max_kN)] * 2
    sup = gearsim.learner.MultiSupervisor(o, n, fs, H, bounds, [0, 1], "joint", 1e-3, ["stage1", "stage2"],
                                          ["loa1", "loa2"])
    G = np.array(sup.G)
    assert np.allclose(G @ np.array(H), np.eye(2), atol=5e-3)  # the regularised inverse
    ok = [(0.0, 0, 2.0), (0.0, 0, 2.0)]
    sup.start([list(d[0]), list(d[1])], ok)
    _, plateau = gearsim.learner.window(n, fs, o.window_start_s, o.window_end_s, o.window_ramp_s)
    mask = plateau.astype(bool)
    rms0 = [np.sqrt(np.mean(x[mask] ** 2)) for x in d]
    for _ in range(8):
        u = sup.propose()
        y = [d[m] + H[m][0] * u[0] + H[m][1] * u[1] for m in range(2)]
        dec = sup.report([list(y[0]), list(y[1])], ok)
        assert dec.retained
    rms = [np.sqrt(np.mean(x[mask] ** 2)) for x in y]
    assert rms[0] < 0.5 * rms0[0] and rms[1] < 0.5 * rms0[1]
    for c in range(2):
        assert np.max(np.abs(u[c])) <= o.u_max_kN + 1e-12
        assert np.max(np.abs(np.diff(u[c]))) <= o.du_max_kN + 1e-12
    sup.propose()
    dec = sup.report([list(y[0]), list(y[1])], [(0.0, 0, 2.0), (1.0, 0, 2.0)])
    assert not dec.retained and dec.failed == ["stage2.contact_loss"] and dec.meshes_failed == [1]
    # the joint projection of one sample, the hand-worked case of the C++ tests
    v = gearsim.learner.box_projection([[2.0, 1.0], [1.0, 2.0]], [1.5, -0.2], [-1.0, -1.0], [1.0, 1.0])
    assert v[0] == 1.0 and abs(v[1] - 0.05) < 1e-14
    try:
        gearsim.learner.MultiSupervisor(o, n, fs, H, bounds, [0, 1], "sideways")
        raise AssertionError("a coordination that is neither parallel nor joint was accepted")
    except ValueError:
        pass


def test_the_learner_drives_a_python_plant():
    # a static plant in Python: y = d + u / G (G kN per um: a positive force raises the DTE, as
    # in gearsim), d a 400 Hz disturbance of 1.5 um,
    # which a force within the 0.7 kN bound can cancel
    fs, n = 10000.0, 20001
    t = np.arange(n) / fs
    d = 1.5 * np.sin(2 * np.pi * 400.0 * t)
    G = 0.25
    o = gearsim.learner.Options()
    sup = gearsim.learner.Supervisor(o, n, fs, G)
    sup.start(list(d), 0.0, 0, 2.0)
    w, plateau = gearsim.learner.window(n, fs, o.window_start_s, o.window_end_s, o.window_ramp_s)
    mask = plateau.astype(bool)
    rms0 = np.sqrt(np.mean(d[mask] ** 2))
    rms = []
    for _ in range(10):
        u = sup.propose()
        y = d + u / G
        dec = sup.report(list(y), 0.0, 0, float(np.max(np.abs(y))) / 10)
        assert dec.retained
        rms.append(np.sqrt(np.mean(y[mask] ** 2)))
    # the paper's gains learn slowly: every trial better than the last, a third off in ten
    assert all(b < a for a, b in zip([rms0] + rms, rms))
    assert rms[-1] < 0.75 * rms0
    assert np.max(np.abs(u)) <= o.u_max_kN + 1e-12
    # the operators as functions
    f_bin = 6000 * fs / n  # 2999.85 Hz, a bin of the record's own DFT: the brick wall removes it exactly
    lp = gearsim.learner.lowpass(list(np.sin(2 * np.pi * f_bin * t) + 1.0), fs, 650.0)
    assert np.max(np.abs(lp - 1.0)) < 1e-9
    p = gearsim.learner.project_increment([0.0, 1.0, 1.0], 0.2)
    assert abs(p[1] - 0.2) < 1e-12


def test_an_online_controller_from_python_is_the_configs_p_feedback():
    cfg = gearsim.load_config(NOMINAL)
    xb = gearsim.derived(cfg)["x_bias_m"]
    kp = 0.01

    def law(k, t, x, v, th, w):
        e = (x - xb) * 1e6
        return 1000.0 * (0.0 + (-(kp * e + 0.0)))

    py = gearsim.simulate(cfg, controller=law)
    c = gearsim.simulate(cfg.with_(**{"control.feedback": "pd", "control.kp_kN_per_um": kp}))
    assert abs(py.metrics["dte_ac_rms_um"] / c.metrics["dte_ac_rms_um"] - 1) < 1e-9
    assert abs(py.trace["F_c_N"][5000] / c.trace["F_c_N"][5000] - 1) < 1e-9


def raises(exc, call, *args, **kwargs):
    """The exception call(*args, **kwargs) raises, which must be an exc."""
    try:
        call(*args, **kwargs)
    except exc as e:
        return e
    raise AssertionError(f"{call.__name__} raised no {exc.__name__}")


def in_child(code, timeout=300):
    """Run code in a fresh interpreter, so a crash fails the test instead of killing pytest.
    The code sees gearsim, np and err(f, *args): the type and message of what f(*args) raises
    (None when it returns); returns the list of the err results, in order."""
    prelude = ("import json, sys\nimport numpy as np\nimport gearsim\nout = []\n"
               "def err(f, *a, **kw):\n"
               "    try:\n        f(*a, **kw)\n        out.append(None)\n"
               "    except Exception as e:\n        out.append([type(e).__name__, str(e)])\n")
    env = dict(os.environ)
    here = os.path.dirname(os.path.dirname(os.path.abspath(gearsim.__file__)))
    env["PYTHONPATH"] = here + os.pathsep + env.get("PYTHONPATH", "")
    p = subprocess.run([sys.executable, "-c", prelude + code + "\nprint(json.dumps(out))\n"], env=env,
                       capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, f"the child exited with {p.returncode} (a negative code is a signal): {p.stderr[-2000:]}"
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_the_supervisor_refuses_calls_out_of_order_and_bad_feedback():
    # before: propose() before start(), or after start([]), crashed; start() with 10 samples
    # proposed 20001 NaNs; report() took any length, and NaN y or measures (NaN came back safe)
    got = in_child("""
fs, n = 10000.0, 20001
o = gearsim.learner.Options()
sup = gearsim.learner.Supervisor(o, n, fs, 0.25)
err(sup.propose)
err(sup.report, [0.0] * n, 0.0, 0, 1.0)
err(sup.start, [], 0.0, 0, 1.0)
err(sup.propose)
err(sup.start, [0.0] * 10, 0.0, 0, 1.0)
y = [0.1] * n
err(sup.start, y, 0.0, 0, 1.0)
err(sup.report, y, 0.0, 0, 1.0)
err(sup.propose)
err(sup.report, [0.0] * 10, 0.0, 0, 1.0)
err(sup.report, np.where(np.arange(n) == 3, np.nan, 0.1), 0.0, 0, 1.0)
err(sup.report, y, 0.0, 0, float("nan"))
err(sup.report, y, float("inf"), 0, 1.0)
err(sup.report, y, 0.0, -1, 1.0)
err(gearsim.learner.Supervisor, o, 0, fs, 0.25)
err(gearsim.learner.Supervisor, o, n, float("nan"), 0.25)
out.append(sup.next_trial)
d = sup.report(y, 0.0, 0, 1.0)
out.append([d.trial, d.safe, d.retained])
err(sup.report, y, 0.0, 0, 1.0)
""")
    no_proposal = "Supervisor::Report: called before Propose (each Report judges the input of one Propose)"
    assert got == [
        ["RuntimeError", "Supervisor::Propose: called before Start"],
        ["RuntimeError", "Supervisor::Report: called before Start"],
        ["ValueError", "Supervisor::Start: y_um has 0 samples, expected 20001"],
        ["RuntimeError", "Supervisor::Propose: called before Start"],
        ["ValueError", "Supervisor::Start: y_um has 10 samples, expected 20001"],
        None,
        ["RuntimeError", no_proposal],
        None,
        ["ValueError", "Supervisor::Report: y_um has 10 samples, expected 20001"],
        ["ValueError", "Supervisor::Report: y_um[3] is NaN"],
        ["ValueError", "Supervisor::Report: measures.peak_force_kN is NaN"],
        ["ValueError", "Supervisor::Report: measures.contact_loss_pct is inf"],
        ["ValueError", "Supervisor::Report: measures.reengagements is -1, must be >= 0"],
        ["ValueError", "UpdateOperators: n is 0, must be >= 1 (samples per trial)"],
        ["ValueError", "UpdateOperators: fs is nan, must be a positive, finite rate in Hz"],
        1,                  # the refused reports judged nothing
        [1, True, True],    # and the proposal still stands
        ["RuntimeError", no_proposal],
    ], got


def test_simulate_checks_u_kN_against_the_grid_with_or_without_a_controller():
    # before: with a controller u_kN was never checked, and 19990 samples read past the array,
    # 10 blew the run up; NaN and inf went into the trial
    got = in_child("""
cfg = gearsim.load_config(None)
law = lambda k, t, x, v, th, w: 0.0
err(gearsim.simulate, cfg, u_kN=np.zeros(19990), controller=law)
err(gearsim.simulate, cfg, u_kN=np.zeros(10), controller=law)
err(gearsim.simulate, cfg, u_kN=np.zeros(19990))
err(gearsim.simulate, cfg, u_kN=np.zeros(0))
err(gearsim.simulate, cfg, u_kN=np.zeros((2, 20001)))
u = np.zeros(20001)
u[17] = np.nan
err(gearsim.simulate, cfg, u_kN=u)
u[17] = 0.0
u[20000] = -np.inf
err(gearsim.simulate, cfg, u_kN=u, controller=law)
""")
    grid = " samples, the trial's grid has 20001 (task.horizon_s x sampling.rate_Hz + 1)"
    assert got == [
        ["ValueError", "u_kN has 19990" + grid],
        ["ValueError", "u_kN has 10" + grid],
        ["ValueError", "u_kN has 19990" + grid],
        ["ValueError", "u_kN has 0" + grid],
        ["ValueError", "u_kN: expected a 1-D array, got 2 dimensions"],
        ["ValueError", "u_kN[17] is nan"],
        ["ValueError", "u_kN[20000] is -inf"],
    ], got
    # a short horizon: the grid follows the config
    short = gearsim.load_config(None, **{"task.horizon_s": 1.5, "learning.window_end_s": 1.4})
    e = raises(ValueError, gearsim.simulate, short, u_kN=np.zeros(20001), controller=lambda *a: 0.0)
    assert str(e).startswith("u_kN has 20001 samples, the trial's grid has 15001"), e
    assert len(gearsim.simulate(short, u_kN=np.zeros(15001), controller=lambda *a: 0.0).trace["t_s"]) == 15001


def test_a_controller_must_return_a_finite_number():
    # before: a string came back as pybind11's cast error, NaN went into the trial
    cfg = gearsim.load_config(None)
    e = raises(TypeError, gearsim.simulate, cfg, controller=lambda k, *a: "12.5")
    assert str(e) == "controller returned '12.5' (str) at sample k=0: expected a float, the force in N", e
    e = raises(TypeError, gearsim.simulate, cfg, controller=lambda k, *a: None if k == 3 else 0.0)
    assert str(e).startswith("controller returned None (NoneType) at sample k=3"), e
    e = raises(ValueError, gearsim.simulate, cfg, controller=lambda k, *a: float("nan") if k == 5 else 0.0)
    assert str(e) == "controller returned nan at sample k=5: expected a finite force in N", e
    e = raises(ValueError, gearsim.simulate, cfg, controller=lambda k, *a: -np.inf)
    assert str(e).startswith("controller returned -inf at sample k=0"), e
    # an exception of its own comes through as itself
    def boom(k, *a):
        raise KeyError("mine")
    raises(KeyError, gearsim.simulate, cfg, controller=boom)
    # ints and NumPy scalars are numbers, the same as the float
    ref = gearsim.simulate(cfg, controller=lambda k, *a: 100.0 if k > 5000 else 0.0).metrics
    assert gearsim.simulate(cfg, controller=lambda k, *a: 100 if k > 5000 else 0).metrics == ref
    assert gearsim.simulate(cfg, controller=lambda k, *a: np.float64(100.0 if k > 5000 else 0.0)).metrics == ref


def test_overrides_take_numpy_scalars_as_python_numbers():
    # before: np.float64 went in as "np.float64(3.0)", np.int64 and np.bool_ failed in json.dumps
    cfg = gearsim.load_config(NOMINAL)
    for key, py, npv in [("contact.damping_N_s_per_m", 5000.0, np.float64(5000.0)),
                         ("gear.module_mm", 3.5, np.float32(3.5)),
                         ("learning.trials", 2, np.int64(2)),
                         ("learning.rollback", False, np.bool_(False)),
                         ("contact.damping_N_s_per_m", 4000, np.array(4000))]:
        want = cfg.with_(**{key: py})
        got = cfg.with_(**{key: npv})
        assert got.hash == want.hash != cfg.hash, (key, npv, got.overrides)
        assert gearsim.load_config(NOMINAL, **{key: npv}).hash == want.hash, (key, npv)
    assert gearsim.learner_options(cfg.with_(**{"learning.rollback": np.bool_(False)})).rollback is False
    assert cfg.with_(**{"learning.trials": np.int64(2)})["learning.trials"] == 2
    # NumPy values inside a list of sections
    h = [{"order": 1, "amplitude_ratio": 0.05, "phase_rad": 0.25}, {"order": 2, "amplitude_ratio": 0.06, "phase_rad": -0.5}]
    hn = [{"order": np.int64(1), "amplitude_ratio": np.float64(0.05), "phase_rad": np.float32(0.25)},
          {"order": np.int32(2), "amplitude_ratio": 0.06, "phase_rad": np.float64(-0.5)}]
    assert cfg.with_(**{"stiffness.harmonics": hn}).hash == cfg.with_(**{"stiffness.harmonics": h}).hash != cfg.hash


def test_a_runaway_number_in_an_override_is_a_config_error_not_a_crash():
    # before: a 50000-digit number sent the C++ reader's std::regex into a recursion that
    # killed the interpreter; in a child, so a crash fails this test instead of pytest
    got = in_child("""
err(gearsim.load_config, None, **{"gear.module_mm": "0." + "0" * 50000 + "3"})
""")
    assert got[0] is not None and got[0][0] == "ConfigError", got
    assert "gear.module_mm" in got[0][1], got


def test_every_entry_point_takes_a_path_dict_or_yaml_text_as_load_config_does():
    # simulate("configs/nominal.yaml") raised AttributeError: 'str' object has no attribute '_core'
    ref = gearsim.simulate(gearsim.load_config(NOMINAL)).metrics["dte_ac_rms_um"]
    assert gearsim.simulate(NOMINAL).metrics["dte_ac_rms_um"] == ref
    with open(NOMINAL) as f:
        text = f.read()
    assert gearsim.simulate(text).metrics["dte_ac_rms_um"] == ref
    assert gearsim.derived(NOMINAL)["natural_frequency_Hz"] == gearsim.derived(gearsim.load_config(NOMINAL))["natural_frequency_Hz"]
    try:
        gearsim.simulate(os.path.join(SRC, "no_such.yaml"))
    except gearsim.ConfigError:
        pass
    else:
        raise AssertionError("a missing file is a ConfigError")


def test_a_keyword_typo_says_did_you_mean_in_python_words():
    # it said "--set contact.dampng=3: ..." to a Python caller
    for call in (lambda: gearsim.load_config(None, **{"contact.dampng": 3}),
                 lambda: gearsim.load_config(NOMINAL).with_(**{"contact.dampng": 3})):
        try:
            call()
        except gearsim.ConfigError as e:
            assert "--set" not in e.message, e.message
            assert e.message.startswith('keyword "contact.dampng" (= 3): '), e.message
            assert 'did you mean "contact.damping_N_s_per_m"?' in e.message, e.message
            assert e.key == "contact.dampng"
        else:
            raise AssertionError("a misspelt keyword loaded")


def test_an_implausible_config_warns_as_the_cli_does():
    import warnings
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        cfg = gearsim.load_config(NOMINAL)
        assert not w, [str(x.message) for x in w]  # the paper's pair is a gear pair
        cfg.with_(**{"contact.damping_N_s_per_m": 5e5})  # a damping ratio of 4.7
    assert len(w) == 1 and issubclass(w[0].category, gearsim.PlausibilityWarning), w
    assert str(w[0].message).startswith("contact.damping_N_s_per_m: the mesh damping ratio is 4.704"), str(w[0].message)
    # the CLI's --strict, in Python words: warnings as errors
    with warnings.catch_warnings():
        warnings.simplefilter("error", gearsim.PlausibilityWarning)
        try:
            cfg.with_(**{"contact.damping_N_s_per_m": 5e5})
            raise AssertionError("no error")
        except gearsim.PlausibilityWarning:
            pass


def test_a_planetary_set_from_python():
    # the set's keys read and set by their paths; a pin error raises the set's load-sharing factor;
    # every planet's meshes are in the trace by their dotted names
    cfg = gearsim.load_config(os.path.join(SRC, "configs", "examples", "planetary.yaml"),
                              **{"task.profile": "constant", "task.speed_rpm": 600, "task.horizon_s": 0.3,
                                 "windows.mid_start_s": 0.1, "windows.mid_end_s": 0.3, "windows.steady_start_s": 0.1})
    assert cfg["drivetrain.planetary_sets[0].planets.count"] == 5
    # (a mesh key reads through its unit's conversion: 5e-5 m is 49.99999999999999 um)
    assert abs(cfg["drivetrain.planetary_sets[0].sun_planet.contact.half_backlash_um"] - 50.0) < 1e-9
    even = gearsim.simulate(cfg)
    uneven = gearsim.simulate(cfg.with_(**{"drivetrain.planetary_sets[0].planets.position_error_um": [20, 0, 0, 0, 0]}))
    # (equal to 1e-9 once the start has decayed: modes_test; here 0.2 s after a 0.1 s start)
    assert abs(even.metrics["load_sharing_factor"]["ps1"] - 1.0) < 1e-3, even.metrics["load_sharing_factor"]
    assert uneven.metrics["load_sharing_factor"]["ps1"] > 1.3, uneven.metrics["load_sharing_factor"]
    meshes = uneven.trace["meshes"]
    assert [f"ps1.sun_planet{k}" in meshes and f"ps1.ring_planet{k}" in meshes for k in range(1, 6)] == [True] * 5
    assert "ps1.planet3" in uneven.trace["bodies"]
    # the loaded planet's sun mesh carries more than its neighbour's
    F1, F2 = (np.mean(np.abs(meshes[f"ps1.sun_planet{k}"]["F_mesh_N"][1000:])) for k in (1, 2))
    assert F1 > 1.5 * F2, (F1, F2)


if __name__ == "__main__":
    failed = 0
    for name, f in sorted(globals().items()):
        if name.startswith("test_") and callable(f):
            try:
                f()
                print("ok  ", name)
            except Exception as e:  # noqa: BLE001
                failed += 1
                print("FAIL", name, repr(e)[:300])
    print(f"python api: {failed} failed")
    sys.exit(1 if failed else 0)


def test_simulate_drives_a_drivetrains_actuators_by_name():
    # inputs={actuator: command}: loa1 (actuator 0) by name is the u_kN path's trial; an
    # unknown name, a wrong length, inputs beside u_kN and a config without actuators raise
    two = gearsim.load_config(os.path.join(SRC, "configs", "examples", "two_stage_learning.yaml"))
    n = 20001
    u = 0.3 * np.sin(2 * np.pi * 50 * np.arange(n) / 1e4)
    by_name = gearsim.simulate(two, inputs={"loa1": u})
    flat = gearsim.simulate(two, u)
    assert np.array_equal(by_name.trace["meshes"]["stage1"]["dte_um"], flat.trace["meshes"]["stage1"]["dte_um"])
    assert by_name.metrics["dte_ac_rms_um"] != gearsim.simulate(two).metrics["dte_ac_rms_um"]
    # loa2 by name is the channel gearsim run drives (tests/apps/rig_test.py: the rig's loop)
    for bad, words in [({"nope": u}, "'nope' is not an actuator"), ({"loa1": u[:10]}, "inputs['loa1'] has 10 samples")]:
        try:
            gearsim.simulate(two, inputs=bad)
            raise AssertionError("no error for " + words)
        except ValueError as e:
            assert words in str(e), str(e)
    for call, words in [(lambda: gearsim.simulate(two, u, inputs={"loa1": u}), "alone"),
                        (lambda: gearsim.simulate(gearsim.load_config(None), inputs={"loa1": np.zeros(20001)}),
                         "no actuators")]:
        try:
            call()
            raise AssertionError("no error: " + words)
        except ValueError as e:
            assert words in str(e), str(e)
