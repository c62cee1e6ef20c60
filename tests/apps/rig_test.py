#!/usr/bin/env python3
"""gearsim rig end to end, with gearsim's own plant as "the rig": for every trial the input
the learner wrote (next_input.csv) is run by gearsim.simulate, its DTE and mesh-force record
and its contact measures are reported, and the decisions, the gains, the executed inputs and
the trade-off trial equal `gearsim run`'s (inputs to 1e-12 kN); without the measures the
contact and force are estimated from the DTE (and said so); a record at another rate is
resampled with a warning; a crash between the journal line and the next input is repaired
(the stale input refused and written again), a cut journal line is dropped; bad records are
exit 2 with file:line:col and change nothing.

usage: rig_test.py GEARSIM SOURCE_DIR (PYTHONPATH: the build's python folder)"""
import json
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from testkit import Checks, table, text  # noqa: E402

import h5py
import numpy as np

import gearsim

exe, src = sys.argv[1], sys.argv[2]
nominal = os.path.join(src, "configs", "nominal.yaml")
work = tempfile.mkdtemp(prefix="gearsim_rig_")
_t = Checks(exe)
check, run = _t.check, _t.run






def read_input(d):
    a = np.loadtxt(os.path.join(d, "next_input.csv"), delimiter=",", skiprows=1)
    return a[:, 0], a[:, 1]


def write_trial(path, t, dte, force=None):
    cols = [t, dte] + ([force] if force is not None else [])
    header = "t_s,dte_um" + (",mesh_force_kN" if force is not None else "")
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=header, comments="", fmt="%.17g")


def rig_trial(cfg, d, j, measures=True, force=True):
    """one trial of the rig: run next_input.csv on the plant, report it"""
    t, u = read_input(d)
    r = gearsim.simulate(cfg, u)
    tr = r.trace
    write_trial(f"{work}/trial{j}.csv", t, np.asarray(tr["dte_um"]), np.asarray(tr["mesh_force_kN"]) if force else None)
    args = ["rig", "report", d, "--measured", f"{work}/trial{j}.csv"]
    if measures:
        with open(f"{work}/m{j}.json", "w") as f:
            json.dump({k: r.metrics[k] for k in ("contact_loss_pct", "reengagements", "mesh_force_peak_kN")}, f)
        args += ["--measures", f"{work}/m{j}.json"]
    return run(args), u


cfg = gearsim.load_config(nominal)
trials = cfg["learning.trials"] if False else 10
run(["run", nominal, "--out", f"{work}/run"])
summary = json.load(open(f"{work}/run/summary.json"))
with h5py.File(f"{work}/run/trace.h5") as h:
    u_run = h["u_exec"][()]

# --- the loop, with the record's force and the contact measures
d = f"{work}/session"
run(["rig", "init", nominal, "--out", d])
inputs = []
for j in range(trials + 1):
    p, u = rig_trial(cfg, d, j)
    inputs.append(u)
journal = [json.loads(line) for line in open(f"{d}/trials.jsonl")]
check("a journal line per trial, each with trial and retained",
      [x["trial"] for x in journal] == list(range(trials + 1)) and all("retained" in x for x in journal))
check("the decisions are gearsim run's", [x["retained"] for x in journal[1:]] == [t["retained"] for t in summary["trials"][1:]])
check("the gains are gearsim run's",
      all(x["decision"]["gamma_used"] == t["gamma"] for x, t in zip(journal[1:], summary["trials"][1:])))
worst = max(float(np.max(np.abs(inputs[j] - u_run[j]))) for j in range(trials + 1))
check(f"the executed inputs are gearsim run's to 1e-12 kN (worst {worst:.1e})", worst <= 1e-12)
p = run(["rig", "select", d])
sel = json.load(open(f"{d}/selection.json"))
check("the trade-off trial is gearsim run's", sel["tradeoff"] == summary["selected"]["tradeoff"]["trial"], p.stdout)
p = run(["rig", "status", d])
check("status prints a row per trial", len([l for l in p.stdout.splitlines() if l[:1].isdigit()]) == trials + 1, p.stdout)

# --- without the measures and the force: estimated from the DTE, and marked so
e = f"{work}/estimated"
run(["rig", "init", nominal, "--out", e])
for j in range(3):
    rig_trial(cfg, e, j, measures=False, force=False)
ej = [json.loads(line) for line in open(f"{e}/trials.jsonl")]
check("estimated measures are marked", all(x["measures"] == "estimated" and x["force"] == "estimated" for x in ej))
base = gearsim.simulate(cfg)
est = ej[0]["metrics"]
check(f"the DTE metrics are exact without the force ({est['dte_ac_rms_um']:.6f} um)",
      abs(est["dte_ac_rms_um"] - base.metrics["dte_ac_rms_um"]) < 1e-9)
check(f"the force estimated from the DTE's second difference is the plant's within 5 % "
      f"({est['mesh_force_ac_rms_kN']:.4f} against {base.metrics['mesh_force_ac_rms_kN']:.4f} kN AC RMS)",
      abs(est["mesh_force_ac_rms_kN"] / base.metrics["mesh_force_ac_rms_kN"] - 1) < 0.05)
check(f"the contact loss estimated from it errs on the safe side, within 2 points ({est['contact_loss_pct']:.2f} "
      f"against {base.metrics['contact_loss_pct']:.2f} %)",
      0 <= est["contact_loss_pct"] - base.metrics["contact_loss_pct"] < 2.0)

# --- a record at 20 kHz is resampled, with a warning
r = f"{work}/resampled"
run(["rig", "init", nominal, "--out", r])
t, u = read_input(r)
tr = base.trace
t2 = np.linspace(0, t[-1], 2 * len(t) - 1)
write_trial(f"{work}/fine.csv", t2, np.interp(t2, t, tr["dte_um"]), np.interp(t2, t, tr["mesh_force_kN"]))
p = run(["rig", "report", r, "--measured", f"{work}/fine.csv"])
check("another rate: resampled, with a warning", "resampled onto the learning grid" in p.stderr, p.stderr)
rec = np.loadtxt(f"{r}/records/trial_0000.csv", delimiter=",", skiprows=1)
check("the resampled record is the grid's", rec.shape[0] == len(t) and np.max(np.abs(rec[:, 1] - tr["dte_um"])) < 1e-9)

# --- crashes: the input written before the journal line is restored; a cut line is dropped
c = f"{work}/crash"
shutil.copytree(d, c)
lines = open(f"{c}/trials.jsonl").read().splitlines(True)
with open(f"{c}/trials.jsonl", "w") as f:  # the last decision's line cut half-way
    f.writelines(lines[:-1])
    f.write(lines[-1][: len(lines[-1]) // 2])
p = run(["rig", "report", c, "--measured", f"{work}/trial{trials}.csv", "--measures", f"{work}/m{trials}.json"], code=2)
check("a cut journal line is dropped and the stale input refused and written again",
      "written again" in p.stderr and np.array_equal(read_input(c)[1], inputs[trials]), p.stderr)
p = run(["rig", "report", c, "--measured", f"{work}/trial{trials}.csv", "--measures", f"{work}/m{trials}.json"])
check("then the trial reports again, the same decision",
      [json.loads(x) for x in open(f"{c}/trials.jsonl")][-1]["retained"] == journal[-1]["retained"])
check("and the next input is the uninterrupted session's", open(f"{c}/next_input.csv").read() == open(f"{d}/next_input.csv").read())

# --- bad input: exit 2, located, nothing changed
before = open(f"{d}/trials.jsonl").read()
with open(f"{work}/bad.csv", "w") as f:
    f.write("t_s,dte_um\n0,1\n0.0001,abc\n")
p = run(["rig", "report", d, "--measured", f"{work}/bad.csv"], code=2)
check("a bad record: exit 2 at file:line:col", f"{work}/bad.csv:3:" in p.stderr, p.stderr)
with open(f"{work}/short.csv", "w") as f:
    f.write("t_s,dte_um\n0,1\n0.0001,2\n")
p = run(["rig", "report", d, "--measured", f"{work}/short.csv"], code=2)
check("a record that does not span the grid: exit 2", "spans" in p.stderr, p.stderr)
with open(f"{work}/bad.json", "w") as f:
    f.write('{"contact_loss_pct": -1, "reengagements": 0, "mesh_force_peak_kN": 1}')
p = run(["rig", "report", d, "--measured", f"{work}/trial0.csv", "--measures", f"{work}/bad.json"], code=2)
check("bad measures: exit 2, named", "contact_loss_pct" in p.stderr, p.stderr)
check("nothing changed", open(f"{d}/trials.jsonl").read() == before)

# --- a two-stage drivetrain, two channels (loa1 on stage1, loa2 on stage2): one input column
# per actuator, a DTE and force column pair per mesh, the measures per mesh; the rig's
# decisions, gains and inputs are gearsim run's
two = os.path.join(src, "configs", "examples", "two_stage_learning.yaml")
ts_trials = 4
run(["run", two, "--set", f"learning.trials={ts_trials}", "--out", f"{work}/ts_run"])
ts_summary = json.load(open(f"{work}/ts_run/summary.json"))
with h5py.File(f"{work}/ts_run/trace.h5") as h:
    ts_u = {c: h["u_exec"][c][()] for c in ("loa1", "loa2")}
ts_cfg = gearsim.load_config(two, **{"learning.trials": ts_trials})
ts = f"{work}/two_stage"
p = run(["rig", "init", two, "--set", f"learning.trials={ts_trials}", "--out", ts])
head = open(f"{ts}/next_input.csv").readline().strip()
check("two stages: next_input.csv has a column per actuator", head == "t_s,loa1.u_kN,loa2.u_kN,motor.T_N_m,aux2.T_N_m", head)
ts_inputs = []


def ts_rig_trial(d, j, measures=True, force=True):
    a = np.loadtxt(f"{d}/next_input.csv", delimiter=",", skiprows=1)
    names = open(f"{d}/next_input.csv").readline().strip().split(",")[1:]
    u = {n.split(".")[0]: a[:, 1 + i] for i, n in enumerate(names)}
    r = gearsim.simulate(ts_cfg, inputs=u)
    cols, header = [a[:, 0]], ["t_s"]
    for m in ("stage1", "stage2"):
        cols.append(np.asarray(r.trace["meshes"][m]["dte_um"]))
        header.append(f"{m}.dte_um")
        if force:
            cols.append(np.asarray(r.trace["meshes"][m]["mesh_force_kN"]))
            header.append(f"{m}.mesh_force_kN")
    np.savetxt(f"{work}/ts{j}.csv", np.column_stack(cols), delimiter=",", header=",".join(header), comments="", fmt="%.17g")
    args = ["rig", "report", d, "--measured", f"{work}/ts{j}.csv"]
    if measures:
        per = {m["name"]: {k: m[k] for k in ("contact_loss_pct", "reengagements", "mesh_force_peak_kN")}
               for m in r.metrics["meshes"]}
        with open(f"{work}/tsm{j}.json", "w") as f:
            json.dump(per, f)
        args += ["--measures", f"{work}/tsm{j}.json"]
    return run(args), u, r


for j in range(ts_trials + 1):
    p, u, _ = ts_rig_trial(ts, j)
    ts_inputs.append(u)
tj = [json.loads(line) for line in open(f"{ts}/trials.jsonl")]
check("two stages: the decisions are gearsim run's",
      [x["retained"] for x in tj[1:]] == [t["retained"] for t in ts_summary["trials"][1:]], [x["retained"] for x in tj])
check("two stages: the gains are gearsim run's",
      all(x["decision"]["gamma_used"] == t["gamma"] for x, t in zip(tj[1:], ts_summary["trials"][1:])))
worst = max(float(np.max(np.abs(ts_inputs[j][c] - ts_u[c][j]))) for j in range(ts_trials + 1) for c in ts_u)
learned = max(float(np.max(np.abs(ts_inputs[ts_trials][c]))) for c in ts_u)
check(f"two stages: both channels' inputs are gearsim run's to 1e-12 kN (worst {worst:.1e}; the last peaks at "
      f"{learned:.3f} kN)", worst <= 1e-12 and learned > 0.05)
check("two stages: the motor and aux2 columns stay 0",
      all(np.max(np.abs(ts_inputs[j][c])) == 0 for j in range(ts_trials + 1) for c in ("motor", "aux2")))
check("two stages: every mesh's metrics in the journal",
      all(set(x["mesh_metrics"]) == {"stage1", "stage2"} and set(x["given"]) == {"stage1", "stage2"} for x in tj))
p = run(["rig", "select", ts])
sel = json.load(open(f"{ts}/selection.json"))
check("two stages: the representatives are gearsim run's",
      all(sel[k] == ts_summary["selected"][k]["trial"] for k in ("performance", "p2p", "tradeoff")), p.stdout)
p = run(["rig", "status", ts])
check("two stages: status prints every mesh", "per mesh, mid window" in p.stdout and "stage2" in p.stdout, p.stdout)

# estimated from the DTE alone: each mesh's contact law at the task's mesh phase
te = f"{work}/two_stage_estimated"
run(["rig", "init", two, "--out", te])
_, _, r0 = ts_rig_trial(te, 0, measures=False, force=False)
est = {m: v for m, v in json.loads(open(f"{te}/trials.jsonl").readline())["mesh_metrics"].items()}
for m in r0.metrics["meshes"]:
    e = est[m["name"]]
    check(f"two stages, {m['name']} estimated: force AC RMS {e['mesh_force_ac_rms_kN']:.4f} against "
          f"{m['mesh_force_ac_rms_kN']:.4f} kN, contact loss {e['contact_loss_pct']:.2f} against "
          f"{m['contact_loss_pct']:.2f} %, re-engagements {e['reengagements']} against {m['reengagements']}",
          abs(e["mesh_force_ac_rms_kN"] / m["mesh_force_ac_rms_kN"] - 1) < 0.01 and
          abs(e["contact_loss_pct"] - m["contact_loss_pct"]) <= 0.2 and abs(e["reengagements"] - m["reengagements"]) <= 1)
# a record without stage2's DTE: exit 2, named, nothing written
with open(f"{work}/ts_bad.csv", "w") as f:
    f.write("t_s,stage1.dte_um\n0,1\n")
before = open(f"{te}/trials.jsonl").read()
p = run(["rig", "report", te, "--measured", f"{work}/ts_bad.csv"], code=2)
check("two stages: a mesh's column missing is exit 2, named", "stage2.dte_um" in p.stderr and
      open(f"{te}/trials.jsonl").read() == before, p.stderr)
enc = run(["rig", "init", two, "--set", "measurement.dte=encoders", "--out", f"{work}/enc"], code=2)
check("a simulated sensor (measurement.dte: encoders): exit 2, nothing written",
      "measurement.dte" in enc.stderr and not os.path.exists(f"{work}/enc"), enc.stderr)
p = run(["rig", "report", f"{work}/nowhere", "--measured", f"{work}/trial0.csv"], code=2)
check("not a rig folder: exit 2", "not a rig folder" in p.stderr, p.stderr)

shutil.rmtree(work)
sys.exit(_t.finish("rig"))
