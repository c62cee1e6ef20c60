#!/usr/bin/env python3
"""gearsim's speed in one run: the optimised CVODE (build/release) beside the system one
(build/release-system-cvode), and optionally an older build of gearsim ("before").

Prints four tables (CPU time unless it says wall; medians; one machine, one run, so the
ratios are fair even when the machine is noisy):
  1. units, in process (bench_speed): one uncontrolled trial, one low-pass call, one
     learning run, one perturbation case, one compare;
  2. whole commands: gearsim run, compare, perturb --cases 100 --jobs 2 (wall and CPU);
  3. a learning run against its horizon (2, 4, 8, 16 s) and the ratio to the 2 s run;
  4. perturb against its number of cases (optimised build);
  5. sweeps: 200 points of task.speed_rpm with continuation, linear and with backlash;
  6. calibrate: the paper fit (7 parameters, 6 uncontrolled cases);
  7. memory: peak RSS of run --trials 10 and 100, and of one 200 s trial and 10 of them;
  8. drivetrains: one trial's integration of the pair, the two-stage train, the planetary set
     and one of its sun-planet meshes alone as a pair;
  9. issue 26's targets beside today's figures: a perturbation case against a plain program of
     the same plant on the system CVODE (bench_plain_cvode), learning trials' steps against the baseline's,
     perturb and sweep throughput at --jobs 2 against --jobs 1, the per-case overhead outside
     integration, a learning run's cost against its horizon (2, 8, 32 s);
and whether the two builds' figures agree (every figure bench_speed prints, every number
of the run and compare summaries): they are expected to be identical.

usage: bench/speed.py [--config configs/nominal.yaml] [--repeats 5] [--quick]
                      [--before BUILD_DIR]   (e.g. a build of an older commit)
                      [--only memory|drivetrains|targets]   (one table, build/release alone)
The system-CVODE tree is configured and built if it is missing:
  cmake --preset release-system-cvode && cmake --build --preset release-system-cvode
"""
import argparse
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMING = re.compile(r"(^|\.)(wall_s|created_utc|argv|command|config_source|gearsim_version)(\[\d+\])?$")


def build(preset, tree):
    if not os.path.exists(os.path.join(ROOT, tree, "build.ninja")):
        subprocess.run(["cmake", "--preset", preset], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", "--preset", preset], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)


def run_timed(cmd):
    """(wall s, CPU s of the child and its threads) of one command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def run_rss(cmd):
    """(wall s, CPU s, peak RSS MiB) of one command, from its own rusage (os.wait4)."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        raise subprocess.CalledProcessError(p.returncode, cmd)
    return wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0


def memory_table(exe, cfg, work, quick):
    """Issue 26's memory rule: a learning run keeps what the learner and the selection need, so
    its peak RSS is nearly flat in trials and a long horizon's trials do not pile up."""
    long_h = "50" if quick else "200"
    rows = []
    for label, args in ((f"run --trials 10", ["--trials", "10"]), ("run --trials 100", ["--trials", "100"]),
                        (f"one {long_h} s trial", ["--trials", "0", "--set", f"task.horizon_s={long_h}"]),
                        (f"{long_h} s, 10 trials", ["--trials", "10", "--set", f"task.horizon_s={long_h}"])):
        rows.append((label, run_rss([exe, "run", cfg, *args, "--out", os.path.join(work, f"mem-{len(rows)}")])))
    return rows


def drivetrain_table(exe, repeats, work):
    """One uncontrolled trial's integration (the summary's solver wall_s, medians of interleaved
    repeats) of the pair, the two-stage train, the five-planet set and one of the set's
    sun-planet meshes alone as a pair, each on its own example's 2 s task."""
    configs = (("single mesh (configs/nominal.yaml)", "configs/nominal.yaml"),
               ("two stages (configs/examples/two_stage.yaml)", "configs/examples/two_stage.yaml"),
               ("five planets (configs/examples/planetary.yaml)", "configs/examples/planetary.yaml"),
               ("its mesh alone (examples/sun_planet_pair.yaml)", "configs/examples/sun_planet_pair.yaml"))
    walls, steps = {label: [] for label, _ in configs}, {}
    for i in range(repeats):
        for j, (label, config) in enumerate(configs):
            d = os.path.join(work, f"dt-{j}-{i}")
            subprocess.run([exe, "run", config, "--trials", "0", "--out", d], cwd=ROOT, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            with open(os.path.join(d, "summary.json")) as f:
                solver = json.load(f)["trials"][0]["solver"]
            walls[label].append(solver["wall_s"])
            steps[label] = solver["steps"]
    return {label: (median(walls[label]), steps[label]) for label, _ in configs}


def median(v):
    v = sorted(v)
    return v[len(v) // 2]


def bench_speed(tree, cfg, repeats, horizons):
    exe = os.path.join(ROOT, tree, "bench_speed")
    out = subprocess.run([exe, cfg, str(repeats), horizons], cwd=ROOT, check=True, capture_output=True,
                         text=True).stdout
    values, figures = {}, {}
    for line in out.splitlines():
        parts = line.split()
        if parts[0] == "figure":
            figures[parts[1]] = float(parts[2])
        else:
            values[parts[0]] = float(parts[1])
    return values, figures


def leaves(node, prefix=""):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, f"{prefix}.{k}" if prefix else k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, node


def differences(a, b, label):
    out = []
    for key in sorted(set(a) | set(b)):
        if TIMING.search(key):
            continue
        if a.get(key) != b.get(key):
            out.append(f"{label}{key}: {a.get(key)!r} vs {b.get(key)!r}")
    return out


def ratio(a, b):
    return f"{a / b:6.2f}x" if a and b else "     -"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", default="configs/nominal.yaml")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="fewer repeats, horizons 2 and 4, 20 cases")
    ap.add_argument("--before", help="a build folder of an older gearsim: whole commands only")
    ap.add_argument("--only", choices=["memory", "drivetrains", "targets", "horizon"],
                    help="one table alone (7 memory, 8 drivetrains, 9 targets, 9's target 6 alone), on build/release")
    args = ap.parse_args()
    if args.only:
        return only(args)
    repeats = 3 if args.quick else args.repeats
    horizons = "2,4" if args.quick else "2,4,8,16"
    batch = 20 if args.quick else 100
    cfg = args.config

    build("release", "build/release")
    build("release-system-cvode", "build/release-system-cvode")
    trees = {"system": "build/release-system-cvode", "optimised": "build/release"}
    work = tempfile.mkdtemp(prefix="gearsim-speed-")
    try:
        units, figures, whole, summaries = {}, {}, {}, {}
        for name, tree in trees.items():
            units[name], figures[name] = bench_speed(tree, cfg, repeats, horizons)
        exes = {name: os.path.join(ROOT, tree, "gearsim") for name, tree in trees.items()}
        if args.before:
            exes = {"before": os.path.join(os.path.abspath(args.before), "gearsim"), **exes}
        for name, exe in exes.items():
            w = whole.setdefault(name, {})
            for cmd in ("run", "compare"):
                times = []
                for i in range(repeats):
                    out = os.path.join(work, f"{name}-{cmd}-{i}")
                    times.append(run_timed([exe, cmd, cfg, "--out", out]))
                w[cmd] = (median([t[0] for t in times]), median([t[1] for t in times]))
                with open(os.path.join(work, f"{name}-{cmd}-0", "summary.json")) as f:
                    summaries[(name, cmd)] = dict(leaves(json.load(f)))
            w["perturb"] = run_timed([exe, "perturb", cfg, "--cases", str(batch), "--jobs", "2",
                                      "--out", os.path.join(work, f"{name}-perturb")])
        # sweeps: the frequency-response example, linear (the closed-form check's case) and with
        # backlash, 200 points of task.speed_rpm with continuation
        frf = os.path.join(ROOT, "configs", "examples", "frequency_response.yaml")
        sweeps = {}
        for label, extra, cont, jobs in (
                ("linear, up, --jobs 1", ["--set", "terms.backlash=false", "--set", "contact.law=linear"], "up", "1"),
                ("backlash, up, --jobs 1", [], "up", "1"),
                ("backlash, both, --jobs 2", [], "both", "2")):
            times = [run_timed([exes["optimised"], "sweep", frf] + extra +
                               ["--param", "task.speed_rpm=600:2200:200", "--continuation", cont, "--jobs", jobs,
                                "--out", os.path.join(work, f"sweep-{len(sweeps)}-{i}")]) for i in range(repeats)]
            sweeps[label] = (median([t[0] for t in times]), median([t[1] for t in times]))
        # calibrate: the paper fit, 7 parameters to 6 uncontrolled cases (one run: it is long)
        cal = run_timed([exes["optimised"], "calibrate", cfg, "--targets",
                         os.path.join(ROOT, "configs", "calibration", "paper.yaml"), "--jobs", "2",
                         "--out", os.path.join(work, "calibrate")])
        with open(os.path.join(work, "calibrate", "summary.json")) as f:
            cal_evals = json.load(f)["calibration"]["evaluations"]
        cases = {}
        for n in ((5, 10, 20) if args.quick else (10, 20, 40, 100)):
            cases[n] = run_timed([exes["optimised"], "perturb", cfg, "--cases", str(n), "--jobs", "2",
                                  "--out", os.path.join(work, f"cases-{n}")])
        memory = memory_table(exes["optimised"], cfg, work, args.quick)
        drivetrains = drivetrain_table(exes["optimised"], repeats, work)
        targets = targets_table(exes["optimised"], cfg, work, args.quick)
    finally:
        shutil.rmtree(work, ignore_errors=True)

    s, o = units["system"], units["optimised"]
    print(f"gearsim speed ({cfg}; {os.cpu_count()} cores; medians of {repeats}; CPU unless wall)\n")
    print("1. units, in process                    system   optimised   speed-up   target")
    rows = [("one uncontrolled trial", "trial_cpu_ms", "ms", "<= 15 ms"),
            ("one low-pass call (20001 samples)", "lowpass_cpu_ms", "ms", "<= 1.5 ms"),
            ("one learning run (baseline + 10)", "learning_cpu_ms", "ms", ""),
            ("one perturb case", "perturb_case_cpu_ms", "ms", ""),
            ("compare (no control, 2 PIDs, CF-ILC)", "compare_cpu_ms", "ms", "")]
    for label, key, unit, target in rows:
        print(f"   {label:<36} {s[key]:8.2f} {o[key]:10.2f}    {ratio(s[key], o[key])}   {target}")
    print(f"   (uncontrolled trial: {int(o['trial_steps'])} steps)")

    names = list(exes)
    print("\n2. whole commands" + "".join(f"{n:>18}" for n in names) + "   target")
    for cmd, target in (("run", "<= 0.25 s"), ("compare", "<= 0.5 s")):
        print(f"   gearsim {cmd:<12} CPU s " + "".join(f"{whole[n][cmd][1]:18.3f}" for n in names) + f"   {target}")
    print(f"   perturb {batch} --jobs 2 wall s" + "".join(f"{whole[n]['perturb'][0]:18.2f}" for n in names)
          + ("   <= 25 s" if batch == 100 else ""))
    print(f"   perturb {batch} --jobs 2 CPU s " + "".join(f"{whole[n]['perturb'][1]:18.2f}" for n in names)
          + ("   <= 50 s" if batch == 100 else ""))
    if "before" in names:
        b, a = whole["before"], whole["optimised"]
        print("   before -> optimised: run %s, compare %s, perturb wall %s" %
              (ratio(b["run"][1], a["run"][1]).strip(), ratio(b["compare"][1], a["compare"][1]).strip(),
               ratio(b["perturb"][0], a["perturb"][0]).strip()))

    hs = [h for h in horizons.split(",")]
    print("\n3. a learning run against its horizon (CPU ms; x: against the 2 s run; target 16 s <= 9x)")
    print("   horizon s" + "".join(f"{h:>10}" for h in hs))
    for name, u in (("system", s), ("optimised", o)):
        base = u[f"horizon_{hs[0]}_learning_cpu_ms"]
        print(f"   {name:<9}" + "".join(f"{u[f'horizon_{h}_learning_cpu_ms']:10.0f}" for h in hs))
        print(f"   {'':<9}" + "".join(f"{u[f'horizon_{h}_learning_cpu_ms'] / base:9.2f}x" for h in hs))

    print("\n4. perturb against its cases (optimised, --jobs 2)")
    print("   cases    wall s    CPU s   cases/s wall   CPU s/case")
    for n, (wall, cpu) in cases.items():
        print(f"   {n:5d} {wall:9.2f} {cpu:8.2f} {n / wall:14.2f} {cpu / n:12.3f}")

    print("\n5. sweep of task.speed_rpm, 200 points with continuation (configs/examples/frequency_response.yaml)")
    print("   case                          wall s    CPU s   target")
    for label, (wall, cpu) in sweeps.items():
        print(f"   {label:<28} {wall:8.2f} {cpu:8.2f}" + ("   CPU < 10 s" if label.startswith("linear") else ""))

    print("\n6. calibrate: configs/calibration/paper.yaml, 7 parameters, 6 cases, --jobs 2")
    print(f"   {cal_evals} evaluations, wall {cal[0]:.1f} s, CPU {cal[1]:.1f} s   target: wall <= 600 s")

    print_memory(memory)
    print_drivetrains(drivetrains)
    print_targets(targets)

    diffs = differences(figures["system"], figures["optimised"], "bench_speed ")
    for cmd in ("run", "compare"):
        diffs += differences(summaries[("system", cmd)], summaries[("optimised", cmd)], f"{cmd} summary ")
    n_fig = len(figures["optimised"]) + sum(len(summaries[("optimised", c)]) for c in ("run", "compare"))
    print(f"\nagreement, system vs optimised CVODE: {n_fig - len(diffs)} of {n_fig} figures identical")
    for d in diffs[:40]:
        print("   differs:", d)
    return 0


def print_memory(rows):
    print("\n7. memory: peak RSS of a learning run (optimised; issue 26's rule)")
    print("   command                      wall s   peak MiB   ratio   target")
    rss = {label: r[2] for label, r in rows}
    labels = [label for label, _ in rows]
    for i, (label, (wall, cpu, mib)) in enumerate(rows):
        base = rss[labels[i - 1]] if i % 2 else None
        target = ("<= 1.3x" if i == 1 else "<= 2x") if i % 2 else ""
        print(f"   {label:<26} {wall:8.2f} {mib:10.1f}  {ratio(mib, base) if base else '      '}   {target}")


def print_drivetrains(rows):
    print("\n8. drivetrains: one uncontrolled trial's integration (optimised, solver wall_s, medians)")
    print("   model                                            steps     wall s   x single   target")
    base = next(iter(rows.values()))[0]
    for i, (label, (wall, steps)) in enumerate(rows.items()):
        target = ["", "<= 2.5x", "<= 8x", ""][i]
        print(f"   {label:<46} {steps:8d} {wall:10.4f}   {ratio(wall, base)}   {target}")
    (set_wall, set_steps), (own_wall, own_steps) = list(rows.values())[2:4]
    print(f"   the set against its own mesh alone: {set_wall / own_wall:.2f}x the wall, {set_steps / own_steps:.2f}x the "
          f"steps, {(set_wall / set_steps) / (own_wall / own_steps):.2f}x a step (46 states and ten meshes against 4 and one)")


def summary_of(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def plain_table(exe, cfg, work, quick):
    """Issue 26's target 1: a perturbation case against the plain program of the same plant
    on the system CVODE (bench_plain_cvode), interleaved; and whether the two integrate the
    same trial (the plain program's figures beside gearsim's run --trials 0)."""
    plain = os.path.join(os.path.dirname(exe), "bench_plain_cvode")
    if not os.path.exists(plain):
        return None
    n, reps = (10, 3) if quick else (20, 5)
    case, trial, extra, out = [], [], [], ""
    for i in range(reps):
        r = subprocess.run([plain, cfg, "3"], cwd=ROOT, check=True, capture_output=True, text=True)
        out = r.stdout
        trial.append(float(re.search(r"^plain_trial_cpu_ms (\S+)", out, re.M).group(1)) / 1e3)
        cpu = run_timed([exe, "perturb", cfg, "--cases", str(n), "--trials", "0", "--jobs", "1",
                         "--out", os.path.join(work, f"t-plain-{i}")])[1]
        case.append(cpu / n)
        # twice the cases: the difference is n cases' own cost, the process's start-up and
        # config load taken out (what each case of a 10^4-case batch adds)
        cpu2 = run_timed([exe, "perturb", cfg, "--cases", str(2 * n), "--trials", "0", "--jobs", "1",
                          "--out", os.path.join(work, f"t-plain2-{i}")])[1]
        extra.append((cpu2 - cpu) / n)
    figures = {k: float(v) for k, v in re.findall(r"^figure trial\.(\S+) (\S+)", out, re.M)}
    d = os.path.join(work, "t-plain-run")
    subprocess.run([exe, "run", cfg, "--trials", "0", "--out", d], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = summary_of(d)["trials"][0]
    agree = {k: abs(v - base[k]) / max(abs(base[k]), 1e-300) for k, v in figures.items()}
    steps = int(re.search(r"^plain_trial_steps (\d+)", out, re.M).group(1))
    ratios = [c / p for c, p in zip(case, trial)]
    marginal = [c / p for c, p in zip(extra, trial)]
    return {"n": n, "case": median(case), "plain": median(trial), "ratio": median(ratios),
            "ratios": (min(ratios), max(ratios)), "agree": agree, "steps": (steps, base["solver"]["steps"]),
            "extra": median(extra), "marginal": median(marginal), "marginals": (min(marginal), max(marginal))}


def print_plain(p):
    if p is None:
        print("   1. against a plain program of the same plant on the system CVODE: bench_plain_cvode was not "
              "built (no system CVODE)")
        return
    lo, hi = p["ratios"]
    print(f"   1. perturb --trials 0 --jobs 1, {p['n']} cases: {1e3 * p['case']:.1f} ms CPU per case (start-up "
          f"shared); the plain program of the same plant on the system CVODE: {1e3 * p['plain']:.1f} ms per trial: "
          f"{p['ratio']:.2f}x (pairs {lo:.2f}-{hi:.2f}x)   target <= 0.40x")
    mlo, mhi = p["marginals"]
    print(f"      a case beyond the first {p['n']} ({2 * p['n']} cases against {p['n']}, start-up and config load "
          f"taken out): {1e3 * p['extra']:.1f} ms: {p['marginal']:.2f}x the plain trial (pairs {mlo:.2f}-{mhi:.2f}x)")
    worst = max(p["agree"].values())
    print(f"      the same trial: {p['steps'][0]} steps against gearsim's {p['steps'][1]}; figures agree to "
          f"{worst:.1e} relative (" + ", ".join(f"{k} {v:.1e}" for k, v in p["agree"].items()) + ")")


def targets_table(exe, cfg, work, quick):
    """Issue 26's targets 1, 2, 4 and 6, each measured in this run (target 5 is table 8)."""
    t = {"plain": plain_table(exe, cfg, work, quick)}
    # 2: a learning trial's steps against the baseline's, on the nominal run
    d = os.path.join(work, "t-run")
    subprocess.run([exe, "run", cfg, "--out", d], cwd=ROOT, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    trials = summary_of(d)["trials"]
    steps = [x["solver"]["steps"] for x in trials]
    t["steps"] = (steps[0], [s / steps[0] for s in steps[1:]])
    # 4: throughput at --jobs 2 against --jobs 1 (perturb cases, sweep points), and what a
    # case costs beyond its trial's integration (config load, hashing, journal, fsync)
    # (medians of interleaved repeats: the machine is shared, so each ratio is of one run)
    n, reps = (10, 1) if quick else (40, 3)
    pj, sj, integ, cases, batch = {1: [], 2: []}, {1: [], 2: []}, [], [], []
    for i in range(reps):
        for j in (1, 2):
            d = os.path.join(work, f"t-perturb-{j}-{i}")
            pj[j].append(run_timed([exe, "perturb", cfg, "--cases", str(n), "--trials", "0", "--jobs", str(j),
                                    "--out", d])[0])
            if j == 1:
                # each case's own share outside its trials' integration, timed inside the case
                shares, integrated = [], 0.0
                for name in os.listdir(os.path.join(d, "cases")):
                    with open(os.path.join(d, "cases", name)) as f:
                        rec = json.load(f)["record"]
                    shares.append((rec["wall_s"] - rec["integration_s"]) / rec["wall_s"])
                    integrated += rec["integration_s"]
                cases.append(median(shares))
                # the whole command's wall against its own cases' integration: start-up, config,
                # the case records and their renames, cases.csv and the summary
                batch.append((pj[1][-1] - integrated) / pj[1][-1])
            sj[j].append(run_timed([exe, "sweep", cfg, "--param", f"contact.damping_N_s_per_m=3000:7000:{n}",
                                    "--jobs", str(j), "--out", os.path.join(work, f"t-sweep-{j}-{i}")])[0])
        d = os.path.join(work, f"t-trial-{i}")
        subprocess.run([exe, "run", cfg, "--trials", "0", "--out", d], cwd=ROOT, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        integ.append(summary_of(d)["trials"][0]["solver"]["wall_s"])
    t["jobs"] = (n, {j: median(v) for j, v in pj.items()}, {j: median(v) for j, v in sj.items()}, median(integ),
                 median(cases), median(batch))
    t["horizon"] = horizon_table(exe, cfg, work, reps)
    return t


def horizon_table(exe, cfg, work, reps):
    """Target 6: a learning run's CPU (medians of interleaved repeats) at 2, 8 and 32 s."""
    h = {2: [], 8: [], 32: []}
    for i in range(reps):
        for k in h:
            h[k].append(run_timed([exe, "run", cfg, "--set", f"task.horizon_s={k}",
                                   "--out", os.path.join(work, f"t-h{k}-{i}")])[1])
    return {k: median(v) for k, v in h.items()}


def print_horizon(h):
    per = {k: v / k for k, v in h.items()}
    print("   6. a learning run's CPU against its horizon: " + ", ".join(f"{k} s {v:.2f} s" for k, v in h.items()))
    slope = (h[32] - h[8]) / 24.0
    fixed = h[8] - 8 * slope
    print("      per second of horizon: " + ", ".join(f"{k} s {v:.3f}" for k, v in per.items()) +
          f"; 2 s and 8 s against 32 s: {per[2] / per[32]:.2f}x, {per[8] / per[32]:.2f}x")
    print(f"      as a + b H through 8 and 32 s: a = {fixed:.3f} s fixed, b = {slope:.4f} s per s; the 2 s run "
          f"{100 * (h[2] - (fixed + 2 * slope)) / h[2]:+.1f} % off that line")
    # the least-squares line through the three: each run's distance from it, of its own cost
    xs, ys = list(h), [h[k] for k in h]
    mx, my = sum(xs) / 3.0, sum(ys) / 3.0
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    a = my - b * mx
    off = {x: 100 * (y - (a + b * x)) / y for x, y in zip(xs, ys)}
    print(f"      least-squares a + b H through all three: a = {a:.3f} s, b = {b:.4f} s per s; off it: " +
          ", ".join(f"{x} s {v:+.1f} %" for x, v in off.items()) +
          f"   target within 10 % (largest {max(abs(v) for v in off.values()):.1f} %)")


def print_targets(t):
    print("\n9. issue 26's targets (optimised, build/release)")
    print_plain(t["plain"])
    base, r = t["steps"]
    print(f"   2. learning trials' steps / the baseline's ({base} steps): max {max(r):.2f}x, mean "
          f"{sum(r) / len(r):.2f}x   target <= 1.15x")
    n, pj, sj, integ, share, batch = t["jobs"]
    print(f"   4. perturb --trials 0, {n} cases: --jobs 1 {pj[1]:.2f} s, --jobs 2 {pj[2]:.2f} s: "
          f"{pj[1] / pj[2]:.2f}x   target >= 1.8x")
    print(f"      sweep, {n} points: --jobs 1 {sj[1]:.2f} s, --jobs 2 {sj[2]:.2f} s: {sj[1] / sj[2]:.2f}x"
          "   target >= 1.8x")
    case = pj[1] / n
    print(f"      a case at --jobs 1: {1e3 * case:.1f} ms of the batch's wall; inside each case, {100 * share:.1f} % "
          f"of its time is outside its trial's integration (median over cases)   target <= 5 %")
    print(f"      the whole command at --jobs 1: {100 * batch:.1f} % of its wall is outside its own cases' integration "
          "(start-up, config, case records, cases.csv, summary)   target <= 5 %")
    print(f"      (a separate run --trials 0 integrates in {1e3 * integ:.1f} ms, another process's figure: "
          f"{100 * (case - integ) / case:.1f} % of the batch's per-case wall would be outside it)")
    print_horizon(t["horizon"])


def only(args):
    build("release", "build/release")
    exe = os.path.join(ROOT, "build", "release", "gearsim")
    work = tempfile.mkdtemp(prefix="gearsim-speed-")
    try:
        if args.only == "memory":
            print_memory(memory_table(exe, args.config, work, args.quick))
        elif args.only == "targets":
            print_targets(targets_table(exe, args.config, work, args.quick))
        elif args.only == "horizon":
            print_horizon(horizon_table(exe, args.config, work, 1 if args.quick else args.repeats))
        else:
            print_drivetrains(drivetrain_table(exe, 3 if args.quick else args.repeats, work))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
