#!/usr/bin/env python3
"""gearsim fmu end to end, with fmpy (PyPI) as the importer: the FMU validates with nothing
reported; fmpy's co-simulation at a 0.1 ms communication step gives gearsim.simulate's DTE
and mesh-force AC RMS and its located contact losses and re-engagements, without an input and
with a held one; a parameter set through fmpy is the config's --set; a drivetrain's FMU has
an input per actuator and outputs per mesh; a step off the sampling grid is refused; bad
input is exit 2 with nothing written, and a file gearsim did not write is never replaced.

usage: fmu_test.py GEARSIM SOURCE_DIR (PYTHONPATH: the build's python folder); exit 77 (skip)
without fmpy or when gearsim was built without the FMI headers"""
import contextlib
import io
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from testkit import Checks  # noqa: E402

try:
    import fmpy
    from fmpy.fmi2 import FMU2Slave
    from fmpy.validation import validate_fmu
except ImportError:
    print("fmu: fmpy is not installed (python3 -m pip install fmpy): skipped")
    sys.exit(77)
import numpy as np

import gearsim

exe, src = sys.argv[1], sys.argv[2]
nominal = os.path.join(src, "configs", "nominal.yaml")
work = tempfile.mkdtemp(prefix="gearsim_fmu_")
_t = Checks(exe)
check, run = _t.check, _t.run

probe = subprocess.run([exe, "fmu", nominal, "--out", f"{work}/probe.fmu"], capture_output=True, text=True)
if probe.returncode == 4 and "without the FMI 2.0 headers" in probe.stderr:
    print("fmu: gearsim was built without the FMI 2.0 headers: skipped")
    sys.exit(77)


def ac(x):
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


def rel(a, b):
    return abs(a - b) / abs(b)


def counts(events, mesh=None):
    ev = [e for e in events if mesh is None or e.get("mesh") == mesh]
    return (sum(e["kind"] == "contact_loss" for e in ev),
            sum(e["kind"] in ("reengagement", "flank_switch") for e in ev))


OUT = ["dte_um", "mesh_force_kN", "contact", "contact_losses", "reengagements"]

# the nominal FMU
fmu = f"{work}/plant.fmu"
p = run(["fmu", nominal, "--out", fmu])
check("gearsim fmu names its inputs and outputs", "input  u_kN" in p.stdout and "output dte_um" in p.stdout, p.stdout)
problems = validate_fmu(fmu)
check("fmpy.validate_fmu reports nothing", problems == [], problems)
with zipfile.ZipFile(fmu) as z:
    check("the archive is whole (zip CRCs)", z.testzip() is None)
    names = z.namelist()
check("the archive holds the description, the library and the config",
      names == ["modelDescription.xml", "binaries/linux64/gearsim.so", "resources/config.yaml"], names)
md = fmpy.read_model_description(fmu)
check("co-simulation, model identifier gearsim", md.coSimulation is not None and
      md.coSimulation.modelIdentifier == "gearsim" and md.modelExchange is None)
check("the default experiment is the task's horizon on the sampling grid",
      md.defaultExperiment.stopTime == "2" and md.defaultExperiment.stepSize == "0.0001",
      (md.defaultExperiment.stopTime, md.defaultExperiment.stepSize))
byname = {v.name: v for v in md.modelVariables}
check("the config's keys are parameters with their values",
      byname["contact.half_backlash_um"].causality == "parameter" and
      float(byname["contact.half_backlash_um"].start) == 150.0 and byname["contact.half_backlash_um"].unit == "um")
p2 = run(["fmu", nominal, "--out", f"{work}/again.fmu"])
check("the same config gives the same FMU, byte for byte",
      open(fmu, "rb").read() == open(f"{work}/again.fmu", "rb").read())

n = 20000
t = np.arange(n + 1) * 1e-4
sine = np.where((t >= 0.2) & (t <= 1.6), 0.3 * np.sin(2 * np.pi * 300.0 * t), 0.0)


def cosim(path, start_values=None, u=None, step=1e-4, output=OUT):
    kw = {}
    if u is not None:
        sig = np.zeros(len(t), dtype=[("time", np.float64), ("u_kN", np.float64)])
        sig["time"], sig["u_kN"] = t, u
        kw["input"] = sig
    return fmpy.simulate_fmu(path, step_size=step, output_interval=step, stop_time=2.0, output=output,
                             start_values=start_values or {}, **kw)


def compare(label, r, s, tol_force):
    tr = s.trace
    check(f"{label}: the grid", len(r) == n + 1 and np.array_equal(r["time"], t) if len(r) == n + 1 else False, len(r))
    d = rel(ac(r["dte_um"]), ac(tr["dte_um"]))
    check(f"{label}: DTE AC RMS within 1e-6 of gearsim.simulate ({d:.2g})", d < 1e-6, d)
    f = rel(ac(r["mesh_force_kN"]), ac(tr["mesh_force_kN"]))
    check(f"{label}: force AC RMS within {tol_force:g} of gearsim.simulate ({f:.2g})", f < tol_force, f)
    check(f"{label}: contact at every step as simulate's I_c", np.array_equal(r["contact"], tr["I_c"]),
          int(np.sum(r["contact"] != tr["I_c"])))
    losses, reeng = counts(s.events)
    check(f"{label}: the same located events ({losses} losses, {reeng} re-engagements)",
          int(r["contact_losses"][-1]) == losses and int(r["reengagements"][-1]) == reeng,
          (int(r["contact_losses"][-1]), losses, int(r["reengagements"][-1]), reeng))
    return d, f


# the force's AC RMS is compared to 3e-6: two valid integrations of this vibro-impact trial
# that stop at different times differ by 1e-6 .. 2e-6 there (near-grazing contacts amplify the
# difference), and tightening rtol does not lower it; the DTE's agree to ~1e-8
# no input
cfg = gearsim.load_config(nominal)
r_none, s_none = cosim(fmu), gearsim.simulate(cfg)
compare("no input", r_none, s_none, 1e-6)
# an input that stays from one step to the next lets the FMU's stepper run on past the
# communication point: with none at all its trial is simulate's, to round-off
dmax = float(np.max(np.abs(r_none["dte_um"] - s_none.trace["dte_um"])))
check(f"no input: simulate's trial, to round-off ({dmax:.2g} um)", dmax < 1e-9, dmax)
# a held input: 0.3 kN at 300 Hz. Where it changes at every sample the FMU's stepper stops at
# every sample, as simulate's with the input decided sample by sample does: that differs from
# simulate given the whole input by 1.7e-6
# in the force at rtol 1e-8 (tests/integrate/stepped_trial_test.cpp); at rtol 1e-9, 6e-7
r_sine = cosim(fmu, u=sine)
compare("held sine", r_sine, gearsim.simulate(cfg, u_kN=sine), 3e-6)
# ... and an input new at every sample gives simulate's trial with the input decided sample by
# sample (a controller, in N): a sine over the whole task, no two samples alike (the sine
# above stays at 0 outside 0.2-1.6 s, where the FMU runs on as simulate given the input does)
every = 0.3 * np.sin(2 * np.pi * 300.0 * t + 0.5)
r_every = cosim(fmu, u=every)
online = gearsim.simulate(cfg, controller=lambda k, *state: 1000.0 * every[k])
dmax = float(np.max(np.abs(r_every["dte_um"] - online.trace["dte_um"])))
check(f"an input new at every step: simulate with it decided per sample, to round-off ({dmax:.2g} um)",
      dmax < 1e-9, dmax)
tight = gearsim.load_config(nominal, **{"numerics.rtol": 1e-9})
compare("held sine, numerics.rtol 1e-9 set through fmpy", cosim(fmu, {"numerics.rtol": 1e-9}, u=sine),
        gearsim.simulate(tight, u_kN=sine), 3e-6)
# a parameter: the config with that --set
damped = gearsim.load_config(nominal, **{"contact.damping_N_s_per_m": 7000.0})
compare("contact.damping_N_s_per_m 7000", cosim(fmu, {"contact.damping_N_s_per_m": 7000.0}),
        gearsim.simulate(damped), 3e-6)
# a longer communication step: the input held over 1 ms
held = sine.copy()
for k in range(len(held)):
    held[k] = sine[k - k % 10]
r = cosim(fmu, u=held, step=1e-3)
s = gearsim.simulate(cfg, u_kN=held)
dte = np.asarray(s.trace["dte_um"])[::10]
check("1 ms steps: the DTE at each communication point as simulate's (1e-3 um)",
      len(r) == 2001 and float(np.max(np.abs(r["dte_um"] - dte))) < 1e-3,
      float(np.max(np.abs(r["dte_um"] - dte))) if len(r) == 2001 else len(r))
check("1 ms steps: the same located events", (int(r["contact_losses"][-1]), int(r["reengagements"][-1])) ==
      counts(s.events))

# refusals, each for its own reason (the FMU's message through fmpy's logger)
def refused(label, call, reason):
    log = io.StringIO()
    try:
        with contextlib.redirect_stdout(log):
            call()
        check(label, False, "taken")
    except Exception as e:  # fmpy raises FMICallException on fmi2Error
        check(label, reason in log.getvalue(), (str(e), log.getvalue()[-400:]))


refused("a step that is not whole samples is refused", lambda: cosim(fmu, step=1.5e-4),
        "not a whole number of sampling periods")
refused("a stop time past the horizon is refused", lambda: fmpy.simulate_fmu(fmu, step_size=1e-4, stop_time=2.5),
        "past the task's horizon")
refused("a bad parameter is refused with the config's message",
        lambda: cosim(fmu, {"contact.half_backlash_um": -5.0}), "contact.half_backlash_um")

# the FMI 2.0 state machine, called as other importers call it (fmpy's FMU2Slave)
unzipped = fmpy.extract(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}


def slave():
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="gearsim", instanceName="t")
    s.instantiate()
    return s


def fails(call, reason="not allowed in the state"):
    log = io.StringIO()
    try:
        with contextlib.redirect_stdout(log):
            call()
        return False
    except Exception:
        return reason in log.getvalue()


a = slave()
check("exitInitializationMode before enterInitializationMode is refused", fails(a.exitInitializationMode))
a.setupExperiment(startTime=0.0)
a.enterInitializationMode()
check("setupExperiment in initialization mode is refused", fails(lambda: a.setupExperiment(startTime=0.0)))
a.setReal([vr["contact.damping_N_s_per_m"]], [7000.0])
init_dte = a.getReal([vr["dte_um"]])[0]
damped_dte0 = float(gearsim.simulate(damped).trace["dte_um"][0])
check("outputs are read in initialization mode (x_rel(0))", abs(init_dte - damped_dte0) < 1e-12, (init_dte, damped_dte0))
a.exitInitializationMode()
check("the output at t = 0 is the one read in initialization mode", a.getReal([vr["dte_um"]])[0] == init_dte)
check("enterInitializationMode while stepping is refused", fails(a.enterInitializationMode))
check("a fixed parameter cannot be set while stepping", fails(lambda: a.setReal([vr["contact.damping_N_s_per_m"]], [1.0]), "is a fixed parameter"))
for k in range(500):
    a.setReal([vr["u_kN"]], [float(sine[k])])
    a.doStep(currentCommunicationPoint=k * 1e-4, communicationStepSize=1e-4)
first = a.getReal([vr["dte_um"]])[0]
a.terminate()
check("setReal after terminate is refused", fails(lambda: a.setReal([vr["u_kN"]], [0.0])))
check("doStep after terminate is refused", fails(lambda: a.doStep(currentCommunicationPoint=0.05, communicationStepSize=1e-4)))
a.reset()
a.setupExperiment(startTime=0.0)
a.enterInitializationMode()
a.setReal([vr["contact.damping_N_s_per_m"]], [7000.0])
a.exitInitializationMode()
for k in range(500):
    a.setReal([vr["u_kN"]], [float(sine[k])])
    a.doStep(currentCommunicationPoint=k * 1e-4, communicationStepSize=1e-4)
check("after reset the same run gives the same numbers", a.getReal([vr["dte_um"]])[0] == first)
a.terminate()
a.freeInstance()

# the library needs the C and C++ runtimes alone when the build has the position-independent
# yaml-cpp (scripts/build_yaml_cpp.sh; ctest says which: GEARSIM_YAML_CPP_KIND), else yaml-cpp
# too; nothing of the build machine's
so = os.path.join(unzipped, "binaries", "linux64", "gearsim.so")
if shutil.which("readelf"):
    dyn = subprocess.run(["readelf", "-d", so], capture_output=True, text=True).stdout
    needed = sorted(line.split("[")[1].rstrip("]") for line in dyn.splitlines() if "(NEEDED)" in line)
    allowed = {"libc.so.6", "libm.so.6", "libstdc++.so.6", "libgcc_s.so.1", "ld-linux-x86-64.so.2"}
    inside = os.environ.get("GEARSIM_YAML_CPP_KIND", "pic") == "pic"
    if not inside:
        allowed.add("libyaml-cpp.so.0.7")
    check("the library needs only the runtimes" + ("" if inside else " and yaml-cpp"), set(needed) <= allowed, needed)
    check("no run path of the build machine", "RPATH" not in dyn and "RUNPATH" not in dyn, dyn)
shutil.rmtree(unzipped, ignore_errors=True)

# a drivetrain: an input per actuator, outputs per mesh, the events per mesh
two = os.path.join(src, "configs", "examples", "two_stage_learning.yaml")
run(["fmu", two, "--out", f"{work}/two.fmu"])
check("the drivetrain's FMU validates", validate_fmu(f"{work}/two.fmu") == [])
md2 = fmpy.read_model_description(f"{work}/two.fmu")
ins = [v.name for v in md2.modelVariables if v.causality == "input"]
check("an input per actuator", ins == ["loa1.u_kN", "loa2.u_kN", "motor.T_N_m", "aux2.T_N_m"], ins)
outs = [f"{m}.{o}" for m in ("stage1", "stage2") for o in OUT]
r2 = fmpy.simulate_fmu(f"{work}/two.fmu", step_size=1e-4, output_interval=1e-4, output=outs)
s2 = gearsim.simulate(gearsim.load_config(two))
for m in ("stage1", "stage2"):
    d = rel(ac(r2[f"{m}.dte_um"]), ac(s2.trace["meshes"][m]["dte_um"]))
    check(f"{m}: DTE AC RMS within 1e-6 ({d:.2g})", d < 1e-6, d)
    check(f"{m}: its located events", (int(r2[f"{m}.contact_losses"][-1]), int(r2[f"{m}.reengagements"][-1])) ==
          counts(s2.events, m), ((int(r2[f"{m}.contact_losses"][-1]), int(r2[f"{m}.reengagements"][-1])),
                                 counts(s2.events, m)))

# an actuator model or a feedback law would not run inside the FMU: refused, not ignored
for name, key in (("actuator.yaml", "control.actuator"), ("feedback_pd.yaml", "control.feedback.law")):
    p = run(["fmu", os.path.join(src, "configs", "examples", name), "--out", f"{work}/ctl.fmu"], code=2)
    check(f"{name}: refused, naming {key}, nothing written", key in p.stderr and not os.path.exists(f"{work}/ctl.fmu"),
          p.stderr)

# bad input and files that are not ours
p = run(["fmu", nominal, "--set", "contact.half_backlash_um=-1", "--out", f"{work}/bad.fmu"], code=2)
check("a bad config: exit 2 with its key path, nothing written",
      "contact.half_backlash_um" in p.stderr and not os.path.exists(f"{work}/bad.fmu"), p.stderr)
with open(f"{work}/mine.fmu", "w") as f:
    f.write("a user's file")
p = run(["fmu", nominal, "--out", f"{work}/mine.fmu"], code=2)
check("a file gearsim did not write is refused and kept",
      "--force" in p.stderr and open(f"{work}/mine.fmu").read() == "a user's file", p.stderr)
p = run(["fmu", nominal, "--out", f"{work}/nowhere/x.fmu"], code=4)
check("an unwritable path: exit 4 naming it", f"{work}/nowhere" in p.stderr, p.stderr)
check("no staging left behind", sorted(os.listdir(work)) ==
      sorted(["plant.fmu", "again.fmu", "probe.fmu", "two.fmu", "mine.fmu"]), os.listdir(work))

shutil.rmtree(work)
sys.exit(_t.finish("fmu"))
