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
names the path with a reason and a relative bound (at most 1e-12). Timing fields are not
results and are skipped. Extra fields in today's output are fine (new outputs); a stored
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
    "perturb": ["perturb", "{cfg}", "--cases", "10", "--jobs", "2"],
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

# path regex -> (max relative difference, reason); empty: everything bit-identical
ALLOWED = {}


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


def same(path, old, new, problems):
    if isinstance(old, bool) or isinstance(new, bool) or isinstance(old, str) or old is None:
        if old != new:
            problems.append(f"{path}: {old!r} -> {new!r}")
        return
    if not isinstance(new, (int, float)) or isinstance(new, bool):
        problems.append(f"{path}: number {old!r} -> {new!r}")
        return
    if old == new:
        return
    rel = abs(old - new) / max(abs(old), abs(new))
    for pattern, (bound, _reason) in ALLOWED.items():
        if re.search(pattern, path) and rel <= bound:
            return
    problems.append(f"{path}: {old!r} -> {new!r} (relative {rel:.3g})")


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
        same(path, value, now, problems)
        compared += 1
    return compared, problems


def compare_csv(old_path, new_path):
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
                same(f"cases.csv[{i}].{col}", float(v), float(b[col]), problems)
            except ValueError:
                same(f"cases.csv[{i}].{col}", v, b[col], problems)
            compared += 1
    return compared, problems


def main():
    gearsim, src = sys.argv[1], sys.argv[2]
    cfg = os.path.join(src, "configs", "nominal.yaml")
    failed, total = 0, 0
    with tempfile.TemporaryDirectory() as work:
        for name, args in COMMANDS.items():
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
                m, p2 = compare_csv(os.path.join(DATA, "perturb.cases.csv"), os.path.join(out, "cases.csv"))
                n, problems = n + m, problems + p2
            total += n
            if problems:
                failed += 1
                print(f"FAIL {name}: {len(problems)} of {n} values differ")
                for p in problems[:30]:
                    print("   ", p)
            else:
                print(f"ok   {name}: {n} values identical")
    print(f"regression: {len(COMMANDS) - failed} passed, {failed} failed ({total} values compared)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
