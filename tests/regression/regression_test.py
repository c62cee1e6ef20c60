#!/usr/bin/env python3
"""Behaviour unchanged, shown: run the commands whose summaries were stored before the
redesign (tests/regression/data, made by gearsim 0.1.0 at commit be36fc4 with

    gearsim run configs/nominal.yaml
    gearsim run configs/nominal.yaml --no-rollback
    gearsim ablate configs/nominal.yaml --check
    gearsim compare configs/nominal.yaml
    gearsim perturb configs/nominal.yaml --cases 10 --jobs 2

) and compare every number of every stored summary.json, and every cell of cases.csv,
with today's output at the same path. Numbers must be bit-identical unless ALLOWED below
names the command and path with a reason and a bound. Timing fields are not results and
are skipped. Extra fields in today's output are fine (new outputs); a stored
field that is missing today is a failure unless RENAMED says where it went.

usage: regression_test.py GEARSIM SOURCE_DIR
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")

COMMANDS = {
    "run": ["run", "{cfg}"],
    "norollback": ["run", "{cfg}", "--no-rollback"],
    "ablate_check": ["ablate", "{cfg}", "--check"],
    "compare": ["compare", "{cfg}"],
    # the 0.1 protocol: physical groups only (0.2.0 also scales the control groups, sigma 0.1
    # by default; zeroing them gives the same draws and the same cases as 0.1)
    "perturb": ["perturb", "{cfg}", "--cases", "10", "--jobs", "2", "--set", "perturb.sigma_gain=0", "--set",
                "perturb.sigma_retention=0", "--set", "perturb.sigma_cutoff=0", "--set", "perturb.sigma_bounds=0"],
}

# not results: wall-clock timings, and header fields that describe the invocation
SKIP = re.compile(r"(^|\.)(wall_s|gearsim_version|command|config_source|argv|created_utc|git_commit)$")

# identifiers that changed on purpose, each with its reason (the numbers they describe did not)
CHANGED = {
    "config_hash": "the resolved YAML writes learning.noise_um / noise_seed as measurement.noise_um / "
                   "noise_seed (0.2.0: the noise is the experiment's, not the learner's), so the hash of "
                   "the same config changes",
}

# path in the stored summary -> path today, for fields the redesign moved (none yet)
RENAMED = {}

# what may differ, and why: (command regex, path regex, max relative, absolute floor, reason).
# A value passes when |old - new| <= max(relative x max(|old|, |new|), floor). Everything
# else, and every uncontrolled number (ablate, the baselines trials[0]), is bit-identical.
LEARNING = r"^(run|norollback|compare|perturb)$"
TRIALS = (r"(trials\[[1-9]\d*\]|selected|terminal|controllers\.(cf_ilc|pid|incremental_pid)|cases\.csv\[\d+\]"
          r"|statistics\.[a-z_]+_pct"
          r"|input_bounds\.trials\[[1-9]\d*\])")
FFT = ("0.2.0: the learner's low-pass is computed as a convolution with its own kernel by real "
       "transforms of 40960 points, not by Bluestein over 65536-point ones (the speed issue): the "
       "input moves at round-off, that moves CVODE's step sequence, and the trials then differ "
       "at the integration error (~1e-6), not at round-off")
SPLIT = ("0.2.0: the learning trials' split reference follows the task's mesh phase, so CVODE takes "
         "other (fewer) steps and the trials differ at the integration error")
ALLOWED = [
    (LEARNING, TRIALS + r"\.(.*(_um|_kN|_pct|_kN_per_s2|_rad_per_s|_over_bound|J_mid|C_u|S_RMS|S_P2P)|mean|median|q1|q3|min|max)$", 1e-4, 0.0,
     FFT),
    (LEARNING, r"input_bounds\.trials\[[0-9]+\]\.max_abs_d?u_kN$", 1e-4, 0.0, FFT),
    # the improvements are percentages of a difference, I = 100 (1 - M / M0): a relative
    # change r of M moves I by about 100 r points, so 1e-4 relative of M is 0.01 points of I
    (LEARNING, TRIALS + r"\..*(I_[a-z0-9_]+_pct|S_RMS|S_P2P|suppression_pct)$", 0.0, 0.01, FFT),
    # a speed deviation of the ideal speed loop is round-off of zero (1e-12 rad/s)
    (LEARNING, r"max_speed_deviation_rad_per_s$", 0.0, 1e-10, FFT),
    # the solver's counters follow the step sequence
    (LEARNING, TRIALS + r"\.solver\.(steps|rhs_evals|witness_evals)$", 0.05, 0.0, FFT),
    # the speed PIDs hold their output in split coordinates (omega_c, theta_c) instead of
    # restarting CVODE at every sample: 20099 restarts and 180k steps became ~100 and 41k;
    # their metrics moved at the integration error (within the bounds above)
    (r"^compare$", r"controllers\.(pid|incremental_pid)\.solver\.", 1.0, 0.0,
     "0.2.0: the PID trials integrate split coordinates, not one restart per sample"),
    # learning trial 4 grazes F = 0 once: its third tensile release and the force recovery
    # after it are there at rtol 3e-9, 1e-9 and 3e-10 and not at 1e-8, so they sit inside
    # the integration error; the two events and the two restarts they cause come and go
    (r"^(run|norollback)$", r"trials\[4\]\.(events|events_in_window)\.(tensile_release|force_recovery)$",
     0.0, 1.0, FFT + "; the grazing event of trial 4 is inside the integration error"),
    (r"^(run|norollback)$", r"trials\[4\]\.solver\.(root_returns|reinits)$", 0.0, 2.0,
     FFT + "; the grazing event of trial 4 is inside the integration error"),
    # the split reference follows the stiffness's mesh phase (numerics.split_follows_stiffness,
    # 0.2.0, issue 26): a learning trial takes 0.88-0.98x the baseline's CVODE steps where it
    # took up to 1.58x, and every figure moves at the integration error. Trials 1's and 7's
    # grazing tensile release and force recovery come and go the way trial 4's do: at rtol
    # 1e-11 both references give trial 1 24 and 1, trial 7 5 and 1; at 1e-8 either may miss one
    (LEARNING, TRIALS + r"\.solver\.(steps|rhs_evals|witness_evals)$", 0.5, 0.0, SPLIT),
    (r"^(run|norollback)$", r"trials\[[17]\]\.(events|events_in_window)\.(tensile_release|force_recovery)$",
     0.0, 1.0, SPLIT + "; trial 1's and 7's grazing events are inside the integration error"),
    (r"^(run|norollback)$", r"trials\[[17]\]\.solver\.(root_returns|reinits)$", 0.0, 2.0,
     SPLIT + "; trial 1's and 7's grazing events are inside the integration error"),
    # the no-rollback comparator judges safety against the last safe trial and lowers the gain
    # after an unsafe one (learning.norollback_judge_last_safe, 0.2.0): its audit counts of a
    # batch change; the rollback run and every other figure do not
    (r"^perturb$", r"(norollback_unsafe_(executed|retained))$", 1.0, 10.0,
     "0.2.0: the no-rollback comparator judges against the last safe trial (issue: a slow drift was never flagged)"),
    (r"^norollback$", r"trials\[10\]\.gamma_next$", 1.0, 0.0,
     "0.2.0: the no-rollback comparator lowers the gain after an unsafe trial (trial 10 is the nominal's one)"),
]


ALLOWED_SEEN = []  # paths that differed within ALLOWED, for the report


def leaves(node, prefix=""):
    """(path, value) for every scalar of a JSON tree, lists indexed as [i]."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, f"{prefix}.{k}" if prefix else k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, node


def lookup(tree, path):
    for part in re.findall(r"[^.\[\]]+|\[\d+\]", path):
        if part.startswith("["):
            i = int(part[1:-1])
            if not isinstance(tree, list) or i >= len(tree):
                raise KeyError(path)
            tree = tree[i]
        else:
            if not isinstance(tree, dict) or part not in tree:
                raise KeyError(path)
            tree = tree[part]
    return tree


def same(name, path, old, new, problems):
    if isinstance(old, bool) or isinstance(new, bool) or isinstance(old, str) or old is None:
        if old != new:
            problems.append(f"{path}: {old!r} -> {new!r}")
        return
    if not isinstance(new, (int, float)) or isinstance(new, bool):
        problems.append(f"{path}: number {old!r} -> {new!r}")
        return
    if old == new:
        return
    diff = abs(old - new)
    scale = max(abs(old), abs(new))
    for command, pattern, rel, floor, _reason in ALLOWED:
        if re.search(command, name) and re.search(pattern, path) and diff <= max(rel * scale, floor):
            ALLOWED_SEEN.append(path)
            return
    problems.append(f"{path}: {old!r} -> {new!r} (relative {diff / scale:.3g})")


def compare_summary(name, old, new):
    problems, compared = [], 0
    for path, value in leaves(old):
        if SKIP.search(path) or path in CHANGED:
            continue
        target = RENAMED.get(path, path)
        try:
            now = lookup(new, target)
        except KeyError:
            problems.append(f"{path}: missing today")
            continue
        same(name, path, value, now, problems)
        compared += 1
    return compared, problems


def compare_csv(name, old_path, new_path):
    with open(old_path) as f:
        old = list(csv.DictReader(f))
    with open(new_path) as f:
        new = list(csv.DictReader(f))
    problems, compared = [], 0
    if len(old) != len(new):
        return 0, [f"cases.csv: {len(old)} rows -> {len(new)}"]
    for i, (a, b) in enumerate(zip(old, new)):
        for col, v in a.items():
            if col not in b:
                problems.append(f"cases.csv[{i}].{col}: missing today")
                continue
            try:
                same(name, f"cases.csv[{i}].{col}", float(v), float(b[col]), problems)
            except ValueError:
                same(name, f"cases.csv[{i}].{col}", v, b[col], problems)
            compared += 1
    return compared, problems


def main():
    gearsim, src = sys.argv[1], sys.argv[2]
    cfg = os.path.join(src, "configs", "nominal.yaml")
    failed, total = 0, 0
    with tempfile.TemporaryDirectory() as work:
        for name, args in COMMANDS.items():
            ALLOWED_SEEN.clear()
            out = os.path.join(work, name)
            cmd = [gearsim] + [a.format(cfg=cfg) for a in args] + ["--out", out]
            r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                print(f"FAIL {name}: exit {r.returncode}: {r.stderr.strip()}")
                failed += 1
                continue
            with open(os.path.join(out, "summary.json")) as f:
                new = json.load(f)
            stored = os.path.join(DATA, f"{name}.summary.json")
            with open(stored) as f:
                old = json.load(f)
            n, problems = compare_summary(name, old, new)
            if name == "perturb":
                m, p2 = compare_csv(name, os.path.join(DATA, "perturb.cases.csv"), os.path.join(out, "cases.csv"))
                n, problems = n + m, problems + p2
            total += n
            if problems:
                failed += 1
                print(f"FAIL {name}: {len(problems)} of {n} values differ")
                for p in problems[:30]:
                    print("   ", p)
            else:
                print(f"ok   {name}: {n} values, {n - len(ALLOWED_SEEN)} identical, "
                      f"{len(ALLOWED_SEEN)} within ALLOWED")
    print(f"regression: {len(COMMANDS) - failed} passed, {failed} failed ({total} values compared)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
