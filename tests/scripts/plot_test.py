#!/usr/bin/env python3
"""scripts/plot.py and python3 -m gearsim.plot on short outputs of every command: every expected
figure exists and is a valid, non-empty PNG (and PDF), both write the same figures, two sweep
folders get both figures, a missing matplotlib is one line; the numbers in report.md equal
those in summary.json."""

import json
import os
import re
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_outputs  # noqa: E402
from plot_outputs import sh  # noqa: E402

gearsim, src = sys.argv[1], sys.argv[2]
cfg = os.path.join(src, "configs", "nominal.yaml")
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print(f"FAIL: {name} {detail}")


with tempfile.TemporaryDirectory() as w:
    d = plot_outputs.make(gearsim, src, w, check)
    d["fig"] = os.path.join(w, "fig")
    plot = os.path.join(src, "scripts", "plot.py")
    # degenerate folders: a run without learning trials, a one-case batch, a shard
    deg = {k: os.path.join(w, k) for k in ("run0", "one", "shard")}
    check("run --trials 0", sh(gearsim, "run", cfg, "--trials", "0", "--out", deg["run0"]) == 0)
    check("perturb --cases 1", sh(gearsim, "perturb", cfg, "--cases", "1", "--trials", "1", "--out", deg["one"]) == 0)
    check("perturb shard", sh(gearsim, "perturb", cfg, "--cases", "2", "--trials", "1", "--shard", "1/2",
                               "--out", deg["shard"]) == 0)
    for k, dd in deg.items():
        fig = os.path.join(w, "fig_" + k)
        check(f"plot.py --report on the {k} folder", sh(sys.executable, plot, dd, "--out", fig, "--report") == 0)
    rep = open(os.path.join(w, "fig_shard", "report.md")).read()
    check("a shard's report says it is a shard", "shard 1/2 of a 2-case batch" in rep)
    check("plot.py", sh(sys.executable, plot, d["run"], d["norollback"], d["ablate"], d["compare"], d["perturb"],
                        d["frf"], "--out", d["fig"], "--report") == 0)
    check("plot.py on a two-key sweep", sh(sys.executable, plot, d["map"], "--out", d["fig"]) == 0)
    check("plot.py on a calibration", sh(sys.executable, plot, d["cal"], "--out", d["fig"]) == 0)

    def written(cmd, env=None):
        """The figure files a plotting command wrote (their names), its exit code, its stderr."""
        r = subprocess.run(cmd, capture_output=True, text=True, env=env)
        return sorted(os.path.basename(x) for x in r.stdout.split()), r.returncode, r.stderr

    # the package, as installed beside the built module: the same figures as scripts/plot.py
    pybuild = os.path.join(os.path.dirname(os.path.abspath(gearsim)), "python")
    env = dict(os.environ, PYTHONPATH=pybuild)
    every = [d[k] for k in ("run", "norollback", "ablate", "compare", "perturb", "frf", "map", "cal")]
    by_script = written([sys.executable, plot, *every, "--out", os.path.join(w, "fig_script")])
    by_module = written([sys.executable, "-m", "gearsim.plot", *every, "--out", os.path.join(w, "fig_module")], env)
    check("python3 -m gearsim.plot runs", by_module[1] == 0, by_module[2])
    check("python3 -m gearsim.plot writes the figures scripts/plot.py writes", by_module[0] == by_script[0]
          and len(by_script[0]) == 34, (by_module[0], by_script[0]))
    # two sweep folders at once: each gets its figure
    both = written([sys.executable, plot, d["frf"], d["map"], "--out", os.path.join(w, "fig_both")])
    check("frf and map together draw Figures 15 and 16", both[1] == 0 and "fig15_frequency_response.png" in both[0]
          and "fig16_sweep_map.png" in both[0], both)
    # no matplotlib: one line saying what is missing and how to get it, exit 1
    fake = os.path.join(w, "fake", "matplotlib")
    os.makedirs(fake)
    with open(os.path.join(fake, "__init__.py"), "w") as f:
        f.write("raise ImportError('No module named matplotlib')\n")
    for name, cmd, path in (("scripts/plot.py", [sys.executable, plot], os.path.dirname(fake)),
                            ("python3 -m gearsim.plot", [sys.executable, "-m", "gearsim.plot"],
                             os.path.dirname(fake) + os.pathsep + pybuild)):
        r = subprocess.run(cmd + [d["run"], "--out", os.path.join(w, "fig_none")], capture_output=True, text=True,
                           env=dict(os.environ, PYTHONPATH=path))
        lines = r.stderr.strip().splitlines()
        check(f"{name} without matplotlib: one line, exit 1", r.returncode == 1 and len(lines) == 1
              and "matplotlib" in lines[0] and "pip install" in lines[0] and "Traceback" not in r.stderr,
              (r.returncode, r.stderr))

    # every figure, as a real PNG (signature, IHDR with a sensible size) and a PDF
    names = ["fig02_task", "fig03_improvement", "fig04_cost", "fig05_overlay", "fig06_input", "fig07_ablation",
             "fig08_metric_map", "fig09_compare", "fig10_distributions", "fig11_paired", "fig12_selected_trials",
             "fig13_order_spectrum", "fig14_campbell", "fig15_frequency_response", "fig16_sweep_map",
             "fig17_sensitivity", "fig18_calibration"]
    for n in names:
        p = os.path.join(d["fig"], n + ".png")
        ok = os.path.exists(p) and os.path.getsize(p) > 1000
        if ok:
            with open(p, "rb") as f:
                head = f.read(24)
            ok = head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR"
            wpx, hpx = struct.unpack(">II", head[16:24])
            ok = ok and 300 < wpx < 4000 and 200 < hpx < 4000
        check(f"{n}.png valid", ok)
        pdf = os.path.join(d["fig"], n + ".pdf")
        check(f"{n}.pdf valid", os.path.exists(pdf) and open(pdf, "rb").read(5) == b"%PDF-")

    # the report's numbers are the summaries' numbers
    report = open(os.path.join(d["fig"], "report.md")).read()
    run = json.load(open(os.path.join(d["run"], "summary.json")))
    abl = json.load(open(os.path.join(d["ablate"], "summary.json")))
    per = json.load(open(os.path.join(d["perturb"], "summary.json")))
    cmpj = json.load(open(os.path.join(d["compare"], "summary.json")))

    def row(label):
        m = re.search(r"^\| " + re.escape(label) + r" \|(.*)$", report, re.M)
        return [c.strip() for c in m.group(1).split("|")] if m else None

    b = run["trials"][0]
    sel = run["selected"]["tradeoff"]["trial"]
    t = run["trials"][sel]
    r = row("DTE AC RMS (µm)")
    check("table 1 DTE", r is not None and r[1] == f"{b['dte_ac_rms_um']:.2f}" and r[3] == f"{t['dte_ac_rms_um']:.2f}", r)
    r = row("Mesh-force AC RMS (kN)")
    check("table 1 force", r is not None and r[1] == f"{b['mesh_force_ac_rms_kN']:.3f}"
          and r[3] == f"{t['mesh_force_ac_rms_kN']:.3f}", r)
    r = row("Re-engagements")
    check("table 1 re-engagements", r is not None and r[1] == str(b["reengagements"]) and r[3] == str(t["reengagements"]), r)
    r = row("Representative trial")
    check("table 1 trial", r is not None and r[3] == str(sel), r)
    for key in ("full", "no_tvms", "no_speed_resistance"):
        c = abl["cases"][key]
        r = row(c["label"])
        check(f"table 2 {key}", r is not None and r[1] == f"{c['dte_ac_rms_um']:.2f}"
              and r[4] == f"{c['mesh_force_ac_rms_kN']:.3f}" and r[7] == f"{c['contact_loss_pct']:.2f}"
              and r[10] == str(c["reengagements"]), r)
    c = cmpj["controllers"]["pid"]
    r = row("Traditional PID")
    check("section 3.5 PID", r is not None and r[0] == f"{c['dte_ac_rms_um']:.2f}"
          and r[4] == f"{c['dte_suppression_pct']:.2f}" and r[6] == f"{c['peak_accel_over_bound']:.3f}", r)
    s = per["statistics"]
    r = row("DTE suppression mean (%)")
    check("section 3.6 DTE mean", r is not None and r[1] == f"{s['dte_suppression_pct']['mean']:.2f}", r)
    r = row("Cases with both positive (per 100 cases)")  # a 4-case batch: the counts shown per 100 and as counted
    check("section 3.6 both positive", r is not None and f"({s['both_positive']} of {s['cases']})" in r[1]
          and abs(float(r[1].split()[0]) - 100.0 * s["both_positive"] / s["cases"]) < 0.06, r)
    check("the report says whose minus whose", "ours minus the paper's" in report)
    check("the report names the version and the config hash", f"`{run['config_hash']}`" in report
          and run["gearsim_version"] in report)
    check("the report gives the CF-ILC terminal state", "CF-ILC terminal state" in report)
    for n in names:
        check(f"report embeds {n}", f"]({n}.png)" in report or n in ("fig02_task", "fig04_cost", "fig06_input",
                                                                         "fig16_sweep_map", "fig18_calibration"))
    check("the report prints no nan", "nan" not in report.lower().replace("nanometre", ""), "")

# the rank statistics against independent figures, from the package in the source tree (the
# wrapper loads it without the compiled core)
sys.path.insert(0, os.path.join(src, "scripts"))
import importlib  # noqa: E402
import numpy as np  # noqa: E402
importlib.import_module("plot")
plotmod = importlib.import_module("gearsim.plot.perturb")
iq = [106, 100, 86, 101, 99, 103, 97, 113, 112, 110]
tv = [7, 27, 2, 50, 28, 29, 20, 12, 6, 17]
check("Spearman of the textbook IQ/TV example is -29/165", abs(plotmod.spearman(iq, tv) + 29 / 165) < 1e-12,
      plotmod.spearman(iq, tv))
check("Spearman with ties uses mean ranks", abs(plotmod.spearman([1, 2, 3, 4, 5], [5, 6, 7, 8, 7]) - 0.8207826817) < 1e-9,
      plotmod.spearman([1, 2, 3, 4, 5], [5, 6, 7, 8, 7]))
rng = np.random.default_rng(5)
X = rng.uniform(0.5, 1.5, size=(300, 3))
y = X[:, 0] ** 3 + 0.5 * X[:, 1]
p = plotmod.prcc(X, y)
check("PRCC: the driving factor near 1, the minor one positive, the idle one near 0",
      p[0] > 0.9 and p[1] > 0.3 and abs(p[2]) < 0.15, p)

print(f"plot: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
