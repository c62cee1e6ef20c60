#!/usr/bin/env python3
"""Study perturb.spread_scale against the paper's section 3.6 statistics.

For each scale X, runs

    gearsim perturb CONFIG --cases N --seed S --jobs J \
        --set perturb.spread_scale=X --out WORK/scale_X

(or reads WORK/scale_X/summary.json when that folder already holds the finished
batch), then prints one table: a row per section 3.6 statistic, the paper's value
(data/reference.json, paper.section_3_6) in the first column and one column per
scale, and a last row counting, per scale, the statistics on which that scale is
the closest of all scales to the paper.

Usage:

    python3 scripts/spread_study.py [--gearsim build/release/gearsim]
        [--config configs/nominal.yaml] [--scales 1,1.5,2,2.5,3] [--cases 100]
        [--seed 2026] [--jobs 1] [--work DIR] [--markdown]

The table goes to stdout (plain text, or a markdown table with --markdown);
gearsim's own output and the timings go to stderr. The same inputs give the
same table: gearsim's batches are deterministic in (config, seed, case), and
nothing here depends on time or order of completion.
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# the nine physical factor columns of cases.csv (the ones spread_scale multiplies)
PHYSICAL = ["f_stiffness", "f_speed", "f_resistance", "f_backlash", "f_damping",
            "f_load", "f_te", "f_inertia_pinion", "f_inertia_gear"]


def scale_name(x):
    # one spelling per scale, for the folder and the --set value (1, 1.5, 2.5)
    return format(x, "g")


def load_paper(path):
    with open(path) as f:
        return json.load(f)["paper"]["section_3_6"]


def finished(folder, args, x):
    # a folder is re-used only when its summary is this very batch
    p = os.path.join(folder, "summary.json")
    if not os.path.isfile(p):
        return None
    try:
        with open(p) as f:
            s = json.load(f)
    except (OSError, ValueError):
        return None
    want = "perturb.spread_scale=" + scale_name(x)
    if (s.get("command") != "perturb" or s.get("seed") != args.seed
            or s.get("cases_requested") != args.cases
            or want not in s.get("overrides", [])
            or os.path.abspath(s.get("config_source", "")) != os.path.abspath(args.config)):
        sys.exit("spread_study: %s holds another batch; use another --work" % folder)
    return s


def run_batch(args, x):
    folder = os.path.join(args.work, "scale_" + scale_name(x))
    s = finished(folder, args, x)
    if s is not None:
        print("scale %s: read the finished batch in %s" % (scale_name(x), folder),
              file=sys.stderr)
        return s, folder, None
    cmd = [args.gearsim, "perturb", args.config, "--cases", str(args.cases),
           "--seed", str(args.seed), "--jobs", str(args.jobs),
           "--set", "perturb.spread_scale=" + scale_name(x), "--out", folder]
    print("scale %s: %s" % (scale_name(x), " ".join(cmd)), file=sys.stderr)
    t0 = time.monotonic()
    # one retry: the binary may be rebuilt under us (the journal resumes the batch)
    for attempt in (1, 2):
        rc = subprocess.run(cmd, stdout=sys.stderr).returncode
        if rc == 0:
            break
        print("scale %s: gearsim exit %d (attempt %d)" % (scale_name(x), rc, attempt),
              file=sys.stderr)
    else:
        sys.exit("spread_study: gearsim failed twice at scale %s" % scale_name(x))
    wall = time.monotonic() - t0
    print("scale %s: %.1f s wall" % (scale_name(x), wall), file=sys.stderr)
    s = finished(folder, args, x)
    if s is None:
        sys.exit("spread_study: no summary.json in %s" % folder)
    return s, folder, wall


def floored_share(folder, floor):
    # share of the physical factors that sit at the floor (from cases.csv)
    n = hit = 0
    with open(os.path.join(folder, "cases.csv"), newline="") as f:
        for row in csv.DictReader(f):
            for k in PHYSICAL:
                v = row.get(k, "")
                if v == "":
                    continue
                n += 1
                hit += float(v) <= floor
    return 100.0 * hit / n if n else float("nan")


def collapse(hist, keep):
    # a histogram as shares of its cases over the paper's bars plus "other trials"
    total = sum(hist.values())
    out = {k: hist.get(k, 0) / total for k in keep} if total else {k: 0.0 for k in keep}
    out["other"] = 1.0 - sum(out.values()) if total else 0.0
    return out


def tv_distance(a, b):
    return 0.5 * sum(abs(a[k] - b[k]) for k in a)


def top4(hist):
    # the four most selected trials, ties to the lower trial
    items = sorted(((int(k), v) for k, v in hist.items() if v > 0), key=lambda kv: (-kv[1], kv[0]))
    return " ".join("%d:%s" % (k, fmt_count(v)) for k, v in items[:4])


def fmt_count(v):
    return "%d" % v if float(v).is_integer() else "%.1f" % v


def build_rows(paper, runs):
    # rows: (label, paper value, [value per scale], format, scored)
    rows = []
    for key, name in (("dte_suppression_pct", "DTE suppression %"),
                      ("force_suppression_pct", "force suppression %")):
        p = paper[key]
        for q in ("mean", "median", "q1", "q3"):
            rows.append(("%s %s" % (name, q), p[q],
                         [r["stats"][key][q] for r in runs], "%.2f", True))
        rows.append(("%s IQR (q3 - q1)" % name, p["q3"] - p["q1"],
                     [r["stats"][key]["q3"] - r["stats"][key]["q1"] for r in runs], "%.2f", True))

    # counts per 100 completed cases (the paper's 100; the identity when 100 complete)
    def per100(r, v):
        return 100.0 * v / r["stats"]["completed"]

    for key, name in (("both_positive", "both positive (of 100)"),
                      ("dte_nonnegative", "DTE >= 0 (of 100)"),
                      ("force_nonnegative", "force >= 0 (of 100)")):
        rows.append((name, paper[key], [per100(r, r["stats"][key]) for r in runs], "count", True))
    rows.append(("selected contact loss % median", paper["selected_contact_loss_pct_median"],
                 [r["stats"]["selected_contact_loss_pct_median"] for r in runs], "%.3f", True))
    rows.append(("selected re-engagements median", paper["selected_reengagements_median"],
                 [r["stats"]["selected_reengagements_median"] for r in runs], "%.1f", True))
    for key, name in (("unsafe_executed", "unsafe executed (per 100 cases)"),
                      ("unsafe_retained", "unsafe retained (per 100 cases)"),
                      ("norollback_unsafe_executed", "no-rollback unsafe executed (per 100 cases)")):
        rows.append((name, paper[key], [per100(r, r["stats"]["audit"][key]) for r in runs], "count", True))
    rows.append(("fall-backs to baseline (of 100)", paper["fallback_to_baseline"],
                 [per100(r, r["stats"]["fallback_to_baseline"]) for r in runs], "count", True))

    # figure 12: the paper gives 4 bars (79 cases); its other 21 cases are lumped as
    # "other trials", and so are ours, so the distance is over 5 bins (a lower bound
    # on the distance over every trial)
    ph = {k: v for k, v in paper["selected_trial_histogram"].items()}
    keep = sorted(ph, key=int)
    ph_share = {k: ph[k] / paper["cases"] for k in keep}
    ph_share["other"] = 1.0 - sum(ph_share.values())
    rows.append(("selected-trial top 4 (trial:count)",
                 " ".join("%s:%d" % (k, v) for k, v in sorted(ph.items(), key=lambda kv: (-kv[1], int(kv[0])))),
                 [top4(r["stats"]["selected_trial_histogram"]) for r in runs], "text", False))
    rows.append(("selected-trial histogram TV distance", 0.0,
                 [tv_distance(collapse(r["stats"]["selected_trial_histogram"], keep), ph_share) for r in runs],
                 "%.3f", True))

    # context, not scored
    rows.append(("failed cases", "-", [r["stats"]["failed"] for r in runs], "count", False))
    rows.append(("physical factors at the floor %", "-", [r["floored"] for r in runs], "%.2f", False))
    return rows


def closest(paper_value, values):
    # closest = smallest absolute difference to the paper; every tied scale counts
    d = [round(abs(v - paper_value), 9) for v in values]
    best = min(d)
    return [x == best for x in d]


def render(rows, scales, markdown):
    head = ["statistic", "paper"] + ["x%s" % scale_name(x) for x in scales]
    wins = [0] * len(scales)
    scored = 0
    body = []
    for label, pv, vals, f, is_scored in rows:
        best = closest(pv, vals) if is_scored else [False] * len(vals)
        if is_scored:
            scored += 1
            wins = [w + b for w, b in zip(wins, best)]

        def cell(v, mark=False):
            if f == "text" or isinstance(v, str):
                s = str(v)
            elif f == "count":
                s = fmt_count(v)
            else:
                s = f % v
            if mark:
                s = "**%s**" % s if markdown else s + "*"
            return s

        body.append([label + ("" if is_scored else " (not scored)"), cell(pv)]
                    + [cell(v, b) for v, b in zip(vals, best)])
    # each scale against the default 1 (or the first scale listed): closer / tied / farther
    ref = next((i for i, x in enumerate(scales) if x == 1.0), 0)
    vs = []
    for j in range(len(scales)):
        c = t = a = 0
        for label, pv, vals, f, is_scored in rows:
            if not is_scored:
                continue
            dj, dr = round(abs(vals[j] - pv), 9), round(abs(vals[ref] - pv), 9)
            c += dj < dr
            t += dj == dr
            a += dj > dr
        vs.append("-" if j == ref else "%d/%d/%d" % (c, t, a))
    body.append(["against x%s: closer/tied/farther" % scale_name(scales[ref]), "-"] + vs)
    body.append(["closest to the paper (of %d scored)" % scored, "-"] + [str(w) for w in wins])

    if markdown:
        out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        out += ["| " + " | ".join(r) + " |" for r in body]
    else:
        widths = [max(len(r[i]) for r in [head] + body) for i in range(len(head))]
        line = lambda r: "  ".join(c.ljust(widths[0]) if i == 0 else c.rjust(widths[i])
                                   for i, c in enumerate(r))
        out = [line(head), "  ".join("-" * w for w in widths)] + [line(r) for r in body]
        out.append("(* closest to the paper by absolute difference; ties all marked)")
    return "\n".join(out), wins, scored


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gearsim", default=os.path.join(REPO, "build/release/gearsim"))
    ap.add_argument("--config", default=os.path.join(REPO, "configs/nominal.yaml"))
    ap.add_argument("--scales", default="1,1.5,2,2.5,3")
    ap.add_argument("--cases", type=int, default=100)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--work", default="out/spread_study")
    ap.add_argument("--reference", default=os.path.join(REPO, "data/reference.json"))
    ap.add_argument("--floor", type=float, default=0.05, help="perturb.factor_floor of the config")
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()

    scales = [float(s) for s in args.scales.split(",") if s.strip()]
    if len(set(map(scale_name, scales))) != len(scales):
        sys.exit("spread_study: a scale is listed twice")
    paper = load_paper(args.reference)

    # one gearsim at a time, in the order given
    runs = []
    for x in scales:
        s, folder, wall = run_batch(args, x)
        st = s["statistics"]
        if st.get("failed"):
            print("scale %s: %d failed cases: %s" % (scale_name(x), st["failed"], st.get("failed_cases")),
                  file=sys.stderr)
        runs.append({"stats": st, "floored": floored_share(folder, args.floor), "wall": wall})

    table, wins, scored = render(build_rows(paper, runs), scales, args.markdown)
    print(table)


if __name__ == "__main__":
    main()
