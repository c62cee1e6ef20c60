#!/usr/bin/env python3
"""gearsim calibrate end to end: synthetic recovery (targets made by gearsim from known changed
values on four uncontrolled cases, fitted from the nominal), the outputs, a resume from the
journal, and the refusals (a bad targets file, a chaotic case).

usage: calibrate_test.py GEARSIM SOURCE_DIR"""
import json
import os
import subprocess
import sys
import tempfile

gearsim, src = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="gearsim_calibrate_")
failures = []


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else ": " + str(detail)))
    if not ok:
        failures.append(name)


def run(args, code=0):
    p = subprocess.run([gearsim] + args, capture_output=True, text=True)
    if p.returncode != code:
        raise SystemExit(f"{args}: exit {p.returncode}, expected {code}\n{p.stdout}\n{p.stderr}")
    return p


# the truth: damping x 1.3, TE amplitude x 0.8, C_v x 1.2
truth = {"contact.damping_N_s_per_m": 4783 * 1.3, "transmission_error.amplitude_um": 20 * 0.8,
         "load.speed_linear_N_s_per_rad": 2.040 * 1.2}
sets = sum((["--set", f"{k}={v!r}"] for k, v in truth.items()), [])
run(["ablate"] + sets + ["--out", f"{work}/truth"])
cases = json.load(open(f"{work}/truth/summary.json"))["cases"]
lines = ["parameters:",
         "  - {key: contact.damping_N_s_per_m, min: 2000, max: 12000, scale: log}",
         "  - {key: transmission_error.amplitude_um, min: 5, max: 40}",
         "  - {key: load.speed_linear_N_s_per_rad, min: 0.5, max: 5}",
         "targets:"]
for c in ("full", "no_tvms", "no_backlash", "no_speed_resistance"):
    for m in ("dte_ac_rms_um", "mesh_force_ac_rms_kN"):
        lines.append(f"  - {{case: {c}, metric: {m}, value: {cases[c][m]!r}}}")
with open(f"{work}/targets.yaml", "w") as f:
    f.write("\n".join(lines) + "\n")

p = run(["calibrate", "--targets", f"{work}/targets.yaml", "--jobs", "2", "--out", f"{work}/fit"])
s = json.load(open(f"{work}/fit/summary.json"))
cal = s["calibration"]
for k, v in truth.items():
    got = cal["parameters"][k]
    ok = abs(got["value"] / v - 1) < 0.01 or not got["identifiable"]
    check(f"{k} recovered within 1 % (or flagged)", ok, f"{got['value']} vs {v}")
for k in ("contact.damping_N_s_per_m", "transmission_error.amplitude_um"):
    check(f"{k} is identifiable and within 1 %", cal["parameters"][k]["identifiable"]
          and abs(cal["parameters"][k]["value"] / truth[k] - 1) < 0.01, cal["parameters"][k])
check("the fitted cost is tiny", cal["cost"] < 1e-6, cal["cost"])
check("the summary has the correlation matrix", len(cal["correlation"]["matrix"]) == 3)
check("the summary counts the evaluations by stage",
      cal["evaluations"] == 1 + sum(cal["stages"][k]["evaluations"] for k in ("global", "local", "jacobian")))
fitted = open(f"{work}/fit/calibrated.yaml").read()
check("calibrated.yaml comments each fitted key", fitted.count("# fitted by gearsim calibrate") == 3)
r = run(["config", "--resolved", f"{work}/fit/calibrated.yaml"])
check("calibrated.yaml loads and carries the fitted damping",
      f"damping_N_s_per_m: {cal['parameters']['contact.damping_N_s_per_m']['value']!r}"[:30] in r.stdout, r.stdout[:200])

# a re-run replays every evaluation from the journal and reaches the same fit
p = run(["calibrate", "--targets", f"{work}/targets.yaml", "--jobs", "1", "--out", f"{work}/fit"])
s2 = json.load(open(f"{work}/fit/summary.json"))["calibration"]
t2 = json.load(open(f"{work}/fit/summary.json"))["timing"]
check("the resumed fit replays the journal", t2["replayed_from_journal"] >= cal["evaluations"] - 5, t2["replayed_from_journal"])
check("and gives the same parameters", all(s2["parameters"][k]["value"] == cal["parameters"][k]["value"] for k in truth))


def results(path):
    """a summary without what describes the process: the invocation and the timing"""
    j = json.load(open(path))
    return {k: v for k, v in j.items() if k not in ("invocation", "timing")}


# a kill mid-write: the journal's last line cut in half, three records lost. The resume
# truncates the cut line before appending, so a second resume replays everything, and the
# resumed summary equals the uninterrupted one but for the invocation and the timing
import shutil
shutil.copytree(f"{work}/fit", f"{work}/cut")
os.remove(f"{work}/cut/summary.json")
jl = open(f"{work}/cut/evaluations.jsonl").read().splitlines(keepends=True)
whole = len(jl)
with open(f"{work}/cut/evaluations.jsonl", "w") as f:
    f.write("".join(jl[:-4]) + jl[-4][: len(jl[-4]) // 2])
run(["calibrate", "--targets", f"{work}/targets.yaml", "--jobs", "1", "--out", f"{work}/cut"])
after = open(f"{work}/cut/evaluations.jsonl").read().splitlines()
ok = True
for line in after:
    try:
        json.loads(line)
    except ValueError:
        ok = False
check("after a cut line, every journal line is one whole record", ok and len(after) == whole, (len(after), whole))
run(["calibrate", "--targets", f"{work}/targets.yaml", "--jobs", "1", "--out", f"{work}/cut"])
t3 = json.load(open(f"{work}/cut/summary.json"))["timing"]
check("a second resume replays every evaluation", t3["replayed_from_journal"] == cal["evaluations"],
      (t3, cal["evaluations"]))
check("the resumed summary equals the uninterrupted one but for invocation and timing",
      results(f"{work}/cut/summary.json") == results(f"{work}/fit/summary.json"))

# a measured series: the baseline DTE of a gear with damping 6000 N s/m, fitted by its RMS difference
run(["run", "--set", "contact.damping_N_s_per_m=6000", "--trials", "0", "--format", "csv", "--out", f"{work}/meas"])
with open(f"{work}/series.yaml", "w") as f:
    f.write("parameters:\n  - {key: contact.damping_N_s_per_m, min: 3000, max: 9000, scale: log}\n"
            f"targets:\n  - {{trace: {work}/meas/baseline.csv, column: x_rel_m, loss: rms}}\n"
            "options: {global_evaluations: 10, local_evaluations: 30}\n")
run(["calibrate", "--targets", f"{work}/series.yaml", "--out", f"{work}/series"])
sc = json.load(open(f"{work}/series/summary.json"))["calibration"]
check("a measured series gives back its damping within 1 %",
      abs(sc["parameters"]["contact.damping_N_s_per_m"]["value"] / 6000 - 1) < 0.01, sc["parameters"])
check("its residual is the relative RMS difference, near zero at the fit", sc["residuals"][0]["rms_difference"] < 1e-3,
      sc["residuals"][0])

# the README's example, as written: its measured series ships beside it (configs/calibration/)
example = os.path.join(src, "configs", "calibration", "example.yaml")
run(["calibrate", os.path.join(src, "configs", "nominal.yaml"), "--targets", example, "--out", f"{work}/example"])
ex = json.load(open(f"{work}/example/summary.json"))["calibration"]
check("the README's example runs and fits its three targets", len(ex["residuals"]) == 3 and ex["cost"] < ex["cost_initial"],
      ex["residuals"])

# refusals: exit 2 with the file's line and column, nothing written
with open(f"{work}/bad.yaml", "w") as f:
    f.write("parameters:\n  - {key: contact.no_such, min: 1, max: 2}\ntargets:\n  - {metric: dte_ac_rms_um, value: 1}\n")
p = run(["calibrate", "--targets", f"{work}/bad.yaml", "--out", f"{work}/bad"], code=2)
check("an unknown key is bad.yaml:2:11, exit 2", f"{work}/bad.yaml:2:11: parameters[0].key:" in p.stderr, p.stderr)
check("nothing written", not os.path.exists(f"{work}/bad"))
with open(f"{work}/chaos.yaml", "w") as f:
    f.write("parameters:\n  - {key: contact.damping_N_s_per_m, min: 2000, max: 12000}\n"
            "targets:\n  - {case: no_contact_damping, metric: dte_ac_rms_um, value: 21.24}\n")
p = run(["calibrate", "--targets", f"{work}/chaos.yaml", "--out", f"{work}/chaos"], code=2)
check("a chaotic case is refused", "does not converge under --check" in p.stderr and "--allow-unconverged" in p.stderr,
      p.stderr)

print(f"calibrate: {len(failures)} failed")
sys.exit(1 if failures else 0)
