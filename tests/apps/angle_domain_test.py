#!/usr/bin/env python3
"""gearsim run on a varied task (task.variation) in the angle domain, end to end: every trial's
trace.h5 group is that trial's own task, the ones the memory rule dropped and simulated again
for the file included (their window force AC RMS is the summary's, their final angle their
task's); the summary lists every trial's task, the baseline's too, and the reductions against
each trial's uncontrolled twin; the commands judged against one task (compare, perturb,
sweep, rig) refuse a varied task with exit 2, and the rig refuses the angle domain.

usage: angle_domain_test.py GEARSIM SOURCE_DIR"""
import json
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from testkit import Checks  # noqa: E402

import h5py
import numpy as np

exe, src = sys.argv[1], sys.argv[2]
nominal = os.path.join(src, "configs", "nominal.yaml")
work = tempfile.mkdtemp(prefix="gearsim_angle_")
_t = Checks(exe)
check, run = _t.check, _t.run
VARY = ["--set", "task.variation.speed_sigma=0.02", "--set", "learning.domain=angle"]

out = f"{work}/run"
run(["run", nominal, *VARY, "--trials", "12", "--save-trials", "all", "--out", out])
s = json.load(open(f"{out}/summary.json"))
trials = {t["trial"]: t for t in s["trials"]}
check("every trial lists its task, the baseline too", all("task" in trials[j] for j in range(13)))
check("every learning trial has its uncontrolled twin and the reductions against it",
      all("uncontrolled" in trials[j] and "I_mesh_force_rms_own_pct" in trials[j] for j in range(1, 13)))
speeds = {round(trials[j]["task"]["high_speed_rpm"], 9) for j in range(13)}
check("the trials ran different tasks", len(speeds) == 13, speeds)


def mid_ac(g):
    t = g["t"][()] if "t" in g else None
    t = t if t is not None else np.arange(len(g["mesh_force_kN"])) * 1e-4
    f = g["mesh_force_kN"][()]
    w = (t >= 0.4 - 1e-9) & (t <= 0.6 + 1e-9)
    x = f[w]
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


with h5py.File(f"{out}/trace.h5") as h:
    for j in (9, 10, 11, 12):  # 11 and 12 were dropped by the memory rule and simulated again
        g = h[f"trial_{j}"]
        ac = mid_ac(g)
        check(f"trial {j}'s record is its own task's: the window force AC RMS of the summary "
              f"({ac:.9f} kN)", abs(ac - trials[j]["mesh_force_ac_rms_kN"]) < 1e-9 * trials[j]["mesh_force_ac_rms_kN"],
              (ac, trials[j]["mesh_force_ac_rms_kN"]))
    th = [float(h[f"trial_{j}"]["theta_avg"][-1]) for j in (11, 12)]
    check("the dropped trials end at their own angles", abs(th[0] - th[1]) > 1e-3, th)

for cmd in (["compare", nominal], ["perturb", nominal, "--cases", "2"], ["sweep", nominal, "--param",
            "contact.damping_N_s_per_m=4000:5000:2"], ["rig", "init", nominal]):
    p = run(cmd + ["--set", "task.variation.speed_sigma=0.02", "--out", f"{work}/refused"], code=2)
    check(f"{cmd[0]} refuses a varied task, nothing written",
          "task.variation.speed_sigma" in p.stderr and not os.path.exists(f"{work}/refused"), p.stderr)
p = run(["rig", "init", nominal, "--set", "learning.domain=angle", "--out", f"{work}/refused"], code=2)
check("the rig refuses the angle domain", "learning.domain" in p.stderr and not os.path.exists(f"{work}/refused"),
      p.stderr)

shutil.rmtree(work)
sys.exit(_t.finish("angle_domain"))
