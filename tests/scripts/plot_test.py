#!/usr/bin/env python3
"""scripts/plot.py on short outputs of every command: every expected figure exists and is a
valid, non-empty PNG (and PDF); the numbers in report.md equal those in summary.json."""

import json
import os
import re
import struct
import subprocess
import sys
import tempfile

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


def sh(*args):
    r = subprocess.run(list(args), capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
    return r.returncode


with tempfile.TemporaryDirectory() as w:
    d = {k: os.path.join(w, k) for k in ("run", "norollback", "ablate", "compare", "perturb", "fig")}
    check("run", sh(gearsim, "run", cfg, "--trials", "6", "--out", d["run"]) == 0)
    check("run --no-rollback", sh(gearsim, "run", cfg, "--trials", "3", "--no-rollback", "--out", d["norollback"]) == 0)
    check("ablate", sh(gearsim, "ablate", cfg, "--out", d["ablate"]) == 0)
    check("compare", sh(gearsim, "compare", cfg, "--out", d["compare"]) == 0)
    check("perturb", sh(gearsim, "perturb", cfg, "--cases", "4", "--trials", "2", "--out", d["perturb"]) == 0)
    plot = os.path.join(src, "scripts", "plot.py")
    check("plot.py", sh(sys.executable, plot, d["run"], d["norollback"], d["ablate"], d["compare"], d["perturb"],
                        "--out", d["fig"], "--report") == 0)

    # every figure, as a real PNG (signature, IHDR with a sensible size) and a PDF
    names = ["fig02_task", "fig03_improvement", "fig04_cost", "fig05_overlay", "fig06_input", "fig07_ablation",
             "fig08_metric_map", "fig09_compare", "fig10_distributions", "fig11_paired", "fig12_selected_trials"]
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
    r = row("DTE AC RMS (um)")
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
              and r[9] == str(c["reengagements"]), r)
    c = cmpj["controllers"]["pid"]
    r = row("Traditional PID")
    check("section 3.5 PID", r is not None and r[0] == f"{c['dte_ac_rms_um']:.2f}"
          and r[4] == f"{c['dte_suppression_pct']:.2f}" and r[6] == f"{c['peak_accel_over_bound']:.3f}", r)
    s = per["statistics"]
    r = row("DTE suppression mean (%)")
    check("section 3.6 DTE mean", r is not None and r[1] == f"{s['dte_suppression_pct']['mean']:.2f}", r)
    r = row("Cases with both positive")
    check("section 3.6 both positive", r is not None and r[1] == str(s["both_positive"]), r)
    for n in names:
        check(f"report embeds {n}", f"]({n}.png)" in report or n in ("fig02_task", "fig04_cost", "fig06_input"))

print(f"plot: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
