#!/usr/bin/env python3
"""gearsim sensitivity against SALib (PyPI, a test-only reference): the Sobol' design is
SALib's `sobol.sample(..., scramble=False)` exactly; SALib's `sobol.analyze` and
`morris.analyze`, given gearsim's samples.csv, give gearsim's indices.csv to 1e-9 (the
confidence half-widths, bootstrap with other random draws, within a factor of 1.5); the
Ishigami function's analytic indices within the confidence at N = 4096; the plant's study of
the issue's three keys, a nested drivetrain key with per-mesh outputs, --learning; shards +
merge and a killed-then-resumed run give the same samples.csv and indices.csv as one run;
bad input is exit 2 with nothing written. Skipped (exit 77) without SALib.

usage: sensitivity_test.py GEARSIM SOURCE_DIR"""
import json
import math
import os
import shutil
import sys
import tempfile
import warnings

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from testkit import Checks, table, text  # noqa: E402

try:
    import numpy as np
    from SALib.analyze import morris as salib_morris
    from SALib.analyze import sobol as salib_sobol
    from SALib.sample import sobol as salib_sample
except ImportError as e:
    print(f"sensitivity: SALib is not installed ({e}): skipped (scripts/bootstrap.sh installs it)")
    sys.exit(77)
warnings.simplefilter("ignore")  # SALib's notes on N not a power of 2, constant outputs

gearsim, src = sys.argv[1], sys.argv[2]
nominal = os.path.join(src, "configs", "nominal.yaml")
work = tempfile.mkdtemp(prefix="gearsim_sensitivity_")
_t = Checks(gearsim)
check, run = _t.check, _t.run










def problem(summary):
    params = summary["sensitivity"]["design"]["params"]
    return {"num_vars": len(params), "names": [p["key"] for p in params],
            "bounds": [[p["min"], p["max"]] for p in params]}


def compare(folder, label, second_order=False, levels=4, conf=True):
    """every defined output's indices against SALib's on the folder's own samples (conf: and the
    confidence half-widths, which at a few samples are too noisy to compare)"""
    s = json.load(open(f"{folder}/summary.json"))
    prob = problem(s)
    keys = prob["names"]
    method = s["sensitivity"]["design"]["method"]
    samples = table(f"{folder}/samples.csv")
    ind = table(f"{folder}/indices.csv")
    X = np.array([[float(r[k]) for k in keys] for r in samples])
    worst, ratios, n = 0.0, [], 0
    for out in s["sensitivity"]["outputs"]:
        if not out["defined"]:
            continue
        m = out["metric"]
        Y = np.array([float(r[m]) for r in samples])
        mine = {r["key"]: r for r in ind if r["metric"] == m}
        if method == "sobol":
            S = salib_sobol.analyze(prob, Y, calc_second_order=second_order, seed=1)
            for j, k in enumerate(keys):
                for name in ("S1", "ST"):
                    worst = max(worst, abs(S[name][j] - float(mine[k][name])))
                    if S[name + "_conf"][j] > 1e-6:
                        ratios.append(S[name + "_conf"][j] / float(mine[k][name + "_conf"]))
                if second_order:
                    for i, k2 in enumerate(keys):
                        if i > j:
                            worst = max(worst, abs(S["S2"][j, i] - float(mine[k]["S2:" + k2])))
                            worst = max(worst, abs(S["S2"][j, i] - float(mine[k2]["S2:" + k])))
        else:
            M = salib_morris.analyze(prob, X, Y, num_levels=levels, seed=1)
            for j, k in enumerate(keys):
                for name in ("mu", "mu_star", "sigma"):
                    worst = max(worst, abs(M[name][j] - float(mine[k][name])) / max(1.0, abs(M[name][j])))
                if M["mu_star_conf"][j] > 1e-9:
                    ratios.append(M["mu_star_conf"][j] / float(mine[k]["mu_star_conf"]))
        n += 1
    check(f"{label}: {n} outputs, every index equals SALib's to 1e-9 (worst {worst:.1e})", n > 0 and worst < 1e-9)
    if conf and ratios:
        lo, hi = min(ratios), max(ratios)
        check(f"{label}: confidence half-widths within 1.5x of SALib's ({lo:.2f}..{hi:.2f})", 1 / 1.5 < lo and hi < 1.5)
    return s


# --- the Ishigami function: the design, SALib's estimators, the analytic indices
run(["sensitivity", "--model", "ishigami", "--method", "sobol", "--samples", "4096", "--out", f"{work}/ish"])
ish = table(f"{work}/ish/samples.csv")
X = np.array([[float(r[k]) for k in ("x1", "x2", "x3")] for r in ish])
pi_prob = {"num_vars": 3, "names": ["x1", "x2", "x3"], "bounds": [[-math.pi, math.pi]] * 3}
ref = salib_sample.sample(pi_prob, 4096, calc_second_order=False, scramble=False)
check("the Sobol' design is SALib's unscrambled one, N (D + 2) rows", X.shape == ref.shape and np.array_equal(X, ref))
compare(f"{work}/ish", "Ishigami sobol")
a, b = 7.0, 0.1
V = a * a / 8 + b * math.pi ** 4 / 5 + b * b * math.pi ** 8 / 18 + 0.5
V1, V2, V13 = 0.5 * (1 + b * math.pi ** 4 / 5) ** 2, a * a / 8, b * b * math.pi ** 8 * (1 / 18 - 1 / 50)
exact = {"x1": (V1 / V, (V1 + V13) / V), "x2": (V2 / V, V2 / V), "x3": (0.0, V13 / V)}
within = all(abs(float(r["S1"]) - exact[r["key"]][0]) < float(r["S1_conf"]) and
             abs(float(r["ST"]) - exact[r["key"]][1]) < float(r["ST_conf"]) for r in table(f"{work}/ish/indices.csv"))
check("Ishigami S1 and ST at N = 4096 within their confidence of the analytic values", within)

run(["sensitivity", "--model", "ishigami", "--method", "sobol", "--samples", "512", "--second-order", "--out", f"{work}/ish2"])
X2 = np.array([[float(r[k]) for k in ("x1", "x2", "x3")] for r in table(f"{work}/ish2/samples.csv")])
check("the second-order design is SALib's, N (2D + 2) rows",
      np.array_equal(X2, salib_sample.sample(pi_prob, 512, calc_second_order=True, scramble=False)))
compare(f"{work}/ish2", "Ishigami sobol, second order", second_order=True)
run(["sensitivity", "--model", "ishigami", "--method", "morris", "--samples", "300", "--levels", "6", "--out", f"{work}/ishm"])
compare(f"{work}/ishm", "Ishigami morris", levels=6)

# --- the plant: the study (at 16 base samples), SALib on its outputs
keys3 = ["--param", "contact.half_backlash_um=100:200", "--param", "contact.damping_N_s_per_m=3000:7000",
         "--param", "transmission_error.amplitude_um=15:25"]
run(["sensitivity", nominal, "--method", "sobol", *keys3, "--samples", "16", "--jobs", "2", "--out", f"{work}/p"])
s = compare(f"{work}/p", "nominal sobol", conf=False)
names = [o["metric"] for o in s["sensitivity"]["outputs"]]
check("the outputs include the order amplitudes (order-resolved indices)",
      all(f"dte_order_{k}_um" in names and f"force_order_{k}_kN" in names for k in (1, 2, 3)))
undefined = [o for o in s["sensitivity"]["outputs"] if not o["defined"]]
check("an output without indices says why", all(o["reason"] for o in undefined))
rows = table(f"{work}/p/samples.csv")
check("samples.csv: 16 (3 + 2) rows, a column per key by its path", len(rows) == 80 and
      all(k.split("=")[0] in rows[0] for k in keys3[1::2]))
# a row is `gearsim run --set ... --trials 0`, bit for bit
r7 = rows[7]
sets = sum((["--set", f"{k}={r7[k]}"] for k in problem(s)["names"]), [])
run(["run", nominal, *sets, "--trials", "0", "--out", f"{work}/r7"])
base = json.load(open(f"{work}/r7/summary.json"))["trials"][0]
check("row 7 equals gearsim run --set ... --trials 0",
      all(float(r7[k]) == base[k] for k in ("dte_ac_rms_um", "mesh_force_ac_rms_kN", "contact_loss_pct")))

# morris on the plant, a log factor
run(["sensitivity", nominal, "--method", "morris", "--param", "contact.damping_N_s_per_m=2000:8000:log",
     "--param", "transmission_error.amplitude_um=15:25", "--samples", "6", "--out", f"{work}/pm"])
compare(f"{work}/pm", "nominal morris (a log factor)", conf=False)

# a nested drivetrain key, outputs per mesh
two = os.path.join(src, "configs", "examples", "two_stage.yaml")
run(["sensitivity", two, "--method", "sobol", "--param", "drivetrain.meshes[1].contact.damping_N_s_per_m=2000:6000",
     "--param", "task.high_speed_rpm=900:1100", "--samples", "4", "--out", f"{work}/dt"])
sd = compare(f"{work}/dt", "two-stage drivetrain", conf=False)
dnames = [o["metric"] for o in sd["sensitivity"]["outputs"]]
check("per-mesh outputs of a drivetrain", "stage1.dte_ac_rms_um" in dnames and "stage2.mesh_force_ac_rms_kN" in dnames,
      str(dnames))

# a planetary set: an entry of a list of numbers is a factor (a planet pin's position error),
# the load-sharing factor an output
planetary = os.path.join(src, "configs", "examples", "planetary.yaml")
pin = "drivetrain.planetary_sets[0].planets.position_error_um"
p = run(["sensitivity", planetary, "--method", "sobol", "--param", f"{pin}[0]=0:30", "--samples", "2",
         "--out", f"{work}/bad_pin"], code=2)
check("a list entry the config lacks: exit 2, named", "no element 0" in p.stderr and not os.path.exists(f"{work}/bad_pin"),
      p.stderr)
run(["sensitivity", planetary, "--set", f"{pin}=[0,0,0,0,0]", "--method", "sobol", "--param", f"{pin}[0]=0:30",
     "--samples", "2", "--out", f"{work}/pin"])
pin_rows = table(f"{work}/pin/samples.csv")
# row 0 is Sobol' point 0 (no error), row 3 the A row of point 1 (half the range: 15 um)
ls0, ls3 = (float(pin_rows[r]["load_sharing_factor.ps1"]) for r in (0, 3))
check(f"a pin error as a factor: load sharing an output, 1 without the error, more with 15 um ({ls0:.6f}, {ls3:.4f})",
      float(pin_rows[3][f"{pin}[0]"]) == 15.0 and abs(ls0 - 1) < 1e-3 and ls3 > 1.1)

# --learning: the trade-off trial's reductions are outputs
run(["sensitivity", nominal, "--method", "sobol", "--param", "transmission_error.amplitude_um=15:25",
     "--param", "contact.damping_N_s_per_m=3000:7000", "--samples", "4", "--learning", "--set", "learning.trials=4",
     "--out", f"{work}/pl"])
sl = compare(f"{work}/pl", "nominal sobol --learning", conf=False)
check("--learning: the reductions are outputs",
      {"dte_suppression_pct", "force_suppression_pct"} <= {o["metric"] for o in sl["sensitivity"]["outputs"]})

# --- shards + merge, kill and resume: the files of one run
for i in (1, 2, 3):
    run(["sensitivity", nominal, "--method", "sobol", *keys3, "--samples", "16", "--jobs", "1", "--shard", f"{i}/3",
         "--out", f"{work}/shard{i}"])
check("a shard writes no indices", not os.path.exists(f"{work}/shard1/indices.csv"))
run(["merge", f"{work}/shard1", f"{work}/shard2", f"{work}/shard3", "--out", f"{work}/merged"])
for f in ("samples.csv", "indices.csv"):
    check(f"3 shards merged: {f} equals one run's", text(f"{work}/merged/{f}") == text(f"{work}/p/{f}"))
check("the merged summary is a sensitivity study's",
      json.load(open(f"{work}/merged/summary.json"))["sensitivity"] == s["sensitivity"])
shutil.copytree(f"{work}/p", f"{work}/resumed")
os.remove(f"{work}/resumed/summary.json")
items = sorted(os.listdir(f"{work}/resumed/items"))
for name in items[::3]:
    os.remove(f"{work}/resumed/items/{name}")
p = run(["sensitivity", nominal, "--method", "sobol", *keys3, "--samples", "16", "--out", f"{work}/resumed"])
check("a resumed run re-runs only the rows it lost",
      f"({len(items) - len(items[::3])} resumed)" in p.stdout, p.stdout[-300:])
for f in ("samples.csv", "indices.csv"):
    check(f"resumed: {f} equals one run's", text(f"{work}/resumed/{f}") == text(f"{work}/p/{f}"))

# the analysis settings are not the study's identity: other resamples re-analyse its rows
shutil.copytree(f"{work}/p", f"{work}/reanalysed")
p = run(["sensitivity", nominal, "--method", "sobol", *keys3, "--samples", "16", "--resamples", "50",
         "--out", f"{work}/reanalysed"])
again = {(r["metric"], r["key"]): r for r in table(f"{work}/reanalysed/indices.csv")}
first = {(r["metric"], r["key"]): r for r in table(f"{work}/p/indices.csv")}
check("--resamples 50 on a finished study: every row resumed, the same S1 and ST, other half-widths",
      "(80 resumed)" in p.stdout and all(again[k]["S1"] == first[k]["S1"] and again[k]["ST"] == first[k]["ST"]
                                         for k in first) and any(again[k]["S1_conf"] != first[k]["S1_conf"] for k in first),
      p.stdout[-300:])

# --- bad input: exit 2, nothing written
for args, why in [(["--param", "contact.no_such_key=1:2"], "not a config key"),
                  (["--param", "contact.damping_N_s_per_m=0:7000:log"], "MIN > 0"),
                  (["--param", "contact.damping_N_s_per_m=7000:3000"], "MIN < MAX"),
                  (["--param", "contact.damping_N_s_per_m=-5:7000"], "contact.damping_N_s_per_m")]:
    out = f"{work}/bad"
    p = run(["sensitivity", nominal, "--method", "sobol", *args, "--samples", "4", "--out", out], code=2)
    check(f"bad input ({why}): exit 2, named, nothing written", why in p.stderr and not os.path.exists(out), p.stderr)

shutil.rmtree(work)
sys.exit(_t.finish("sensitivity"))
