#!/usr/bin/env python3
"""gearsim sweep end to end: each point equals `gearsim run --set KEY=V --trials 0` bit for
bit; --jobs, shards + merge and a resume give the same sweep.csv; a linear constant-speed
frequency-response sweep with continuation matches the closed form of the mesh oscillator;
with backlash and low damping the up and down branches differ near resonance.

usage: sweep_test.py GEARSIM SOURCE_DIR"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

gearsim, src = sys.argv[1], sys.argv[2]
nominal = os.path.join(src, "configs", "nominal.yaml")
work = tempfile.mkdtemp(prefix="gearsim_sweep_")
failures = []


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else ": " + detail))
    if not ok:
        failures.append(name)


def run(args, code=0):
    p = subprocess.run([gearsim] + args, capture_output=True, text=True)
    if p.returncode != code:
        raise SystemExit(f"{args}: exit {p.returncode}, expected {code}\n{p.stderr}")
    return p


def rows(folder):
    with open(os.path.join(folder, "sweep.csv")) as f:
        return list(csv.DictReader(f))


def text(path):
    with open(path) as f:
        return f.read()


# the sweep's points are the runs' baselines, bit for bit
values = [2000, 4000, 6000, 8000]
run(["sweep", nominal, "--param", "contact.damping_N_s_per_m=2000:8000:4", "--jobs", "1", "--out", f"{work}/s1"])
sweep = rows(f"{work}/s1")
check("four points", len(sweep) == 4)
for v, row in zip(values, sweep):
    run(["run", nominal, "--set", f"contact.damping_N_s_per_m={v}", "--trials", "0", "--out", f"{work}/r{v}"])
    base = json.load(open(f"{work}/r{v}/summary.json"))["trials"][0]
    same = all(float(row[k]) == base[k] for k in ("dte_ac_rms_um", "mesh_force_ac_rms_kN", "dte_p2p_um",
                                                   "mesh_force_p2p_kN", "mesh_force_peak_kN", "contact_loss_pct"))
    same = same and int(row["reengagements"]) == base["reengagements"]
    check(f"point damping={v} equals run --set ... --trials 0", same, f"{row} vs {base}")

# threads, shards + merge, resume: the same file
run(["sweep", nominal, "--param", "contact.damping_N_s_per_m=2000:8000:4", "--jobs", "2", "--out", f"{work}/s2"])
check("--jobs 2 gives the same sweep.csv", text(f"{work}/s1/sweep.csv") == text(f"{work}/s2/sweep.csv"))
for i in (1, 2):
    run(["sweep", nominal, "--param", "contact.damping_N_s_per_m=2000:8000:4", "--shard", f"{i}/2",
         "--out", f"{work}/shard{i}"])
run(["merge", f"{work}/shard1", f"{work}/shard2", "--out", f"{work}/merged"])
check("two shards merged give the same sweep.csv", text(f"{work}/s1/sweep.csv") == text(f"{work}/merged/sweep.csv"))
p = run(["sweep", nominal, "--param", "contact.damping_N_s_per_m=2000:8000:4", "--out", f"{work}/s1"])
check("a second run into the folder resumes every point", "4 resumed" in p.stdout, p.stdout)
check("the resumed sweep.csv is the same", text(f"{work}/s1/sweep.csv") == text(f"{work}/s2/sweep.csv"))

# --learning: the point's trade-off reductions are the run's
run(["sweep", nominal, "--values", "contact.damping_N_s_per_m=4783", "--learning", "--set", "learning.trials=4",
     "--out", f"{work}/learn"])
lp = rows(f"{work}/learn")[0]
run(["run", nominal, "--trials", "4", "--out", f"{work}/learnrun"])
lr = json.load(open(f"{work}/learnrun/summary.json"))
sel = lr["selected"]["tradeoff"]["trial"]
check("--learning selects the run's trade-off trial", int(lp["selected_trial"]) == sel, f"{lp['selected_trial']} vs {sel}")
if sel > 0:
    t = lr["trials"][sel]
    check("--learning reports the run's reductions", float(lp["dte_suppression_pct"]) == t["I_dte_rms_pct"]
          and float(lp["force_suppression_pct"]) == t["I_mesh_force_rms_pct"], f"{lp} vs {t}")

# bad input: exit 2, nothing written
p = run(["sweep", nominal, "--param", "contact.no_such=1:2:3", "--out", f"{work}/bad"], code=2)
check("an unknown key is exit 2", "not a config key" in p.stderr, p.stderr)
p = run(["sweep", nominal, "--param", "contact.law=1:2:3", "--out", f"{work}/bad"], code=2)
check("a word key is exit 2", "not a numeric key" in p.stderr, p.stderr)
p = run(["sweep", nominal, "--param", "contact.damping_N_s_per_m=-5:8000:3", "--out", f"{work}/bad"], code=2)
check("a point out of range is exit 2 before anything runs", "contact.damping_N_s_per_m=-5: c_m must be >= 0" in p.stderr and not os.path.exists(f"{work}/bad"), p.stderr)

# the linear frequency response: no backlash, no TVMS, two-sided law, constant speed; the DTE
# amplitude at the mesh order against |X| = e_a sqrt(k^2 + (cW)^2) / sqrt((k - mW^2)^2 + (cW)^2)
linear = ["--set", "terms.backlash=false", "--set", "terms.tvms=false", "--set", "terms.speed_resistance=false",
          "--set", "contact.law=linear", "--set", "task.profile=constant", "--set", "task.speed_rpm=1000",
          "--set", "task.horizon_s=0.3", "--set", "task.settle_s=0.1", "--set", "windows.mid_start_s=0.0",
          "--set", "windows.mid_end_s=0.2", "--set", "windows.steady_start_s=0.0", "--set", "learning.window_start_s=0.1",
          "--set", "learning.window_end_s=0.3", "--set", "learning.window_ramp_s=0.02"]
run(["sweep", nominal] + linear + ["--param", "task.speed_rpm=1000:2600:81", "--continuation", "up",
                                   "--out", f"{work}/frf"])
frf = rows(f"{work}/frf")
m = 0.0280625 * 0.11225 / (0.0280625 * 0.0704769465589431**2 + 0.11225 * 0.0352384732794716**2)
k, c, ea, Z = 2.5e8, 4783.0, 20e-6, 25
worst, peak = 0.0, (0, 0)
for row in frf:
    W = Z * float(row["task.speed_rpm"]) * 2 * math.pi / 60
    X = ea * math.hypot(k, c * W) / math.hypot(k - m * W * W, c * W) * 1e6
    got = float(row["dte_order_1_um"])
    worst = max(worst, abs(got / X - 1))
    peak = max(peak, (got, float(row["task.speed_rpm"])))
check("linear sweep: DTE at the mesh order within 1 % of the closed form", worst < 0.01, f"worst {worst:.4f}")
fn = math.sqrt(k / m) / (2 * math.pi)
check("linear sweep: the peak at the natural frequency (748.6 Hz, about 1797 rpm)",
      abs(peak[1] - fn * 60 / Z) <= 20 and abs(fn - 748.6) < 0.1, f"peak at {peak[1]} rpm, f_n {fn}")

# backlash and low damping: the up and down branches differ around resonance
nonlinear = ["--set", "terms.tvms=false", "--set", "terms.speed_resistance=false", "--set", "task.profile=constant",
             "--set", "task.speed_rpm=1000", "--set", "task.horizon_s=0.3", "--set", "task.settle_s=0.1",
             "--set", "windows.mid_start_s=0.0", "--set", "windows.mid_end_s=0.2", "--set", "windows.steady_start_s=0.0",
             "--set", "learning.window_start_s=0.1", "--set", "learning.window_end_s=0.3",
             "--set", "learning.window_ramp_s=0.02", "--set", "contact.damping_N_s_per_m=1500",
             "--set", "transmission_error.amplitude_um=3"]
# 3 um of TE against 10 um of preload deflection: in contact away from resonance, impacting near it
run(["sweep", nominal] + nonlinear + ["--param", "task.speed_rpm=600:2200:81", "--continuation", "both",
                                      "--out", f"{work}/hyst"])
h = rows(f"{work}/hyst")
up = {r["task.speed_rpm"]: float(r["dte_order_1_um"]) for r in h if r["branch"] == "up"}
down = {r["task.speed_rpm"]: float(r["dte_order_1_um"]) for r in h if r["branch"] == "down"}
check("both branches hold every point", len(up) == 81 and len(down) == 81)
gap = [abs(up[s] - down[s]) / max(up[s], down[s]) for s in up]
check("with backlash the branches differ by more than 20 % somewhere near resonance", max(gap) > 0.2,
      f"largest relative gap {max(gap):.3f}")
far = [abs(up[s] - down[s]) / max(up[s], down[s]) for s in up if float(s) < 700 or float(s) > 2150]
check("and agree far from it (below 700 and above 2150 rpm)", max(far) < 0.01, f"{max(far):.4f}")
loss_up = {r["task.speed_rpm"]: float(r["contact_loss_pct"]) for r in h if r["branch"] == "up"}
check("the up branch stays in contact below resonance (no loss at 1000 rpm)", loss_up["1000"] == 0.0)

# the point count is checked arithmetic: 4 axes of 65536 values (2^64) wrapped to 0 and exited 0
p = run(["sweep", nominal] + sum((["--param", f"{k}=1:2:65536"] for k in
         ("contact.damping_N_s_per_m", "load.static_N", "contact.half_backlash_um",
          "transmission_error.amplitude_um")), []) + ["--out", f"{work}/wrap"], code=2)
check("a 2^64-point grid is refused, not wrapped to 0 points", "more than 10^6" in p.stderr
      and not os.path.exists(f"{work}/wrap"), p.stderr)

# an integer key past a 64-bit integer says what was given (it said -9223372036854775808)
p = run(["sweep", nominal, "--values", "gear.teeth_pinion=1e300", "--out", f"{work}/int"], code=2)
check("--values gear.teeth_pinion=1e300 names the value given", "got 1e300" in p.stderr
      and "-9223372036854775808" not in p.stderr, p.stderr)

# a 100,000-point request checks its axes and corners, not every point (it spent ~4 ms a
# point in silence before), and shows progress at once: the first progress line comes before
# a tenth of the points (no clock: the machines are shared); stopped after that line
proc = subprocess.Popen([gearsim, "sweep", nominal, "--param", "contact.damping_N_s_per_m=2000:9000:1000",
                         "--param", "load.static_N=1000:3000:100", "--jobs", "1", "--out", f"{work}/big"],
                        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
first = proc.stderr.readline()
while first and "points" not in first:
    first = proc.stderr.readline()
proc.kill()
proc.wait()
done = int(first.split(":")[1].split("/")[0]) if "/100000 points" in first else -1
check("a 100,000-point sweep shows progress at once, not after a tenth", 0 <= done < 1000, repr(first))
check("and has made its folder", os.path.isdir(f"{work}/big"))

# a planetary set across its mesh-frequency range with continuation (a set key swept too): each
# point is the run's baseline, and the sweep's key reaches the set's meshes
planetary = os.path.join(os.path.dirname(nominal), "examples", "planetary.yaml")
short = ["--set", "task.profile=constant", "--set", "task.horizon_s=0.2", "--set", "task.settle_s=0.05",
         "--set", "windows.mid_start_s=0", "--set", "windows.mid_end_s=0.15", "--set", "windows.steady_start_s=0",
         "--set", "learning.window_start_s=0.05", "--set", "learning.window_end_s=0.2",
         "--set", "learning.window_ramp_s=0.02"]
run(["sweep", planetary, *short, "--param", "task.speed_rpm=400:700:2", "--continuation", "both",
     "--out", f"{work}/planetary"])
ps = rows(f"{work}/planetary")
check("a planetary sweep up and down: four points", len(ps) == 4, str(len(ps)))
# the up branch's first point starts cold, as a run does; the later ones from the last one's state
run(["run", planetary, *short, "--set", "task.speed_rpm=400", "--trials", "0", "--out", f"{work}/planetary400"])
b400 = json.load(open(f"{work}/planetary400/summary.json"))["trials"][0]
up400 = next(r for r in ps if float(r["task.speed_rpm"]) == 400 and r["branch"] == "up")
check("its first point (400 rpm, up) equals run --trials 0", float(up400["dte_ac_rms_um"]) == b400["dte_ac_rms_um"],
      f"{up400['dte_ac_rms_um']} vs {b400['dte_ac_rms_um']}")
run(["sweep", planetary, *short, "--set", "task.speed_rpm=600",
     "--values", "drivetrain.planetary_sets[0].sun_planet.contact.damping_N_s_per_m=500,2000", "--out", f"{work}/pset"])
pv = rows(f"{work}/pset")
check("a set's mesh key sweeps its meshes", len(pv) == 2 and pv[0]["mesh_force_ac_rms_kN"] != pv[1]["mesh_force_ac_rms_kN"],
      str(pv))

print(f"sweep: {len(failures)} failed")
sys.exit(1 if failures else 0)
