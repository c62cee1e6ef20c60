#!/usr/bin/env python3
"""The angle-domain study of docs/angle-domain.md, on configs/nominal.yaml: CF-ILC in the time
domain (the paper's, learning.domain: time) and in the angle domain (learning.domain: angle)
on a task whose speed levels and stage times vary from trial to trial
(task.variation.speed_sigma 0, 1, 2 and 5 %), each over three variation seeds. A run is
`gearsim run` with its 10 trials; its figure is the trade-off trial's reduction of the window
mesh-force (and DTE) AC RMS against the same trial's task run without an input (the summary's
I_mesh_force_rms_own_pct; at 0 % the baseline is that task). The figures angle_domain.png
(reduction against the variation) and angle_domain_trials.png (every trial at 2 %) go to
--figures; the table (markdown) goes to stdout.

    python3 scripts/angle_domain_study.py build/release/gearsim [--work DIR] [--figures DIR] [--jobs 2]
"""

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
NOMINAL = os.path.join(SRC, "configs", "nominal.yaml")
SIGMAS = [0.0, 0.01, 0.02, 0.05]
SEEDS = [1, 2, 3]
DOMAINS = ["time", "angle"]


def run(exe, work, domain, sigma, seed):
    out = os.path.join(work, f"{domain}_{sigma:g}_{seed}")
    args = [exe, "run", NOMINAL, "--out", out, "--force", "--set", f"learning.domain={domain}",
            "--set", f"task.variation.speed_sigma={sigma:g}", "--set", f"task.variation.seed={seed}"]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    s = json.load(open(os.path.join(out, "summary.json")))
    trials = [t for t in s["trials"] if t.get("trial", 0) > 0]

    def own(t, key):  # the reduction against the trial's own uncontrolled task
        return t.get(f"I_{key}_rms_own_pct", t[f"I_{key}_rms_pct"])

    pick = s["selected"]["tradeoff"]["trial"]
    chosen = next((t for t in trials if t["trial"] == pick), None)
    return {"domain": domain, "sigma": sigma, "seed": seed, "tradeoff": pick,
            "force": own(chosen, "mesh_force") if chosen else 0.0, "dte": own(chosen, "dte") if chosen else 0.0,
            "retained": sum(t["retained"] for t in trials),
            "curve": [own(t, "mesh_force") for t in trials]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("gearsim")
    ap.add_argument("--work", default=None)
    ap.add_argument("--figures", default=None)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="gearsim_angle_")
    cases = [(d, s, k) for d in DOMAINS for s in SIGMAS for k in (SEEDS if s > 0 else SEEDS[:1])]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda c: run(a.gearsim, work, *c), cases))
    by = {}
    for r in rows:
        by.setdefault((r["domain"], r["sigma"]), []).append(r)

    print("| speed variation | time domain: force | time: DTE | angle domain: force | angle: DTE |")
    print("|---|---|---|---|---|")
    summary = {}
    for s in SIGMAS:
        cells = []
        for d in DOMAINS:
            rs = by[(d, s)]
            f = [r["force"] for r in rs]
            e = [r["dte"] for r in rs]
            summary[(d, s)] = (sum(f) / len(f), min(f), max(f))
            rng = lambda v: f"{sum(v) / len(v):+.1f} %" + (f" ({min(v):+.1f} .. {max(v):+.1f})" if len(v) > 1 else "")
            cells += [rng(f), rng(e)]
        print(f"| {100 * s:g} % | " + " | ".join(cells) + " |")
    nominal = summary[("angle", 0.0)][0]
    kept = summary[("angle", 0.02)][0] / nominal if nominal else float("nan")
    print(f"\nangle domain at 2 %: {100 * kept:.0f} % of its nominal force reduction ({nominal:.1f} %)")
    print(f"repeatable task: angle {summary[('angle', 0.0)][0]:.2f} % against time {summary[('time', 0.0)][0]:.2f} %")

    if a.figures:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        os.makedirs(a.figures, exist_ok=True)
        fig, ax = plt.subplots(figsize=(6.4, 3.8))
        for d, colour in (("time", "tab:red"), ("angle", "tab:blue")):
            mean = [summary[(d, s)][0] for s in SIGMAS]
            lo = [summary[(d, s)][0] - summary[(d, s)][1] for s in SIGMAS]
            hi = [summary[(d, s)][2] - summary[(d, s)][0] for s in SIGMAS]
            ax.errorbar([100 * s for s in SIGMAS], mean, yerr=[lo, hi], marker="o", capsize=3, color=colour,
                        label=f"{d} domain")
        ax.axhline(0.8 * nominal, color="0.5", lw=0.8, ls="--", label="80 % of the nominal reduction")
        ax.set_xlabel("trial-to-trial speed variation, sigma [%]")
        ax.set_ylabel("mesh-force AC RMS reduction [%]")
        ax.set_title("CF-ILC on a varying task: the trade-off trial against its own task uncontrolled", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.figures, "angle_domain.png"), dpi=130)
        fig, ax = plt.subplots(figsize=(6.4, 3.8))
        for d, colour in (("time", "tab:red"), ("angle", "tab:blue")):
            for i, r in enumerate(by[(d, 0.02)]):
                ax.plot(range(1, len(r["curve"]) + 1), r["curve"], marker=".", color=colour, alpha=0.8,
                        label=f"{d} domain" if i == 0 else None)
        ax.set_xlabel("trial")
        ax.set_ylabel("mesh-force AC RMS reduction [%]")
        ax.set_title("every trial at 2 % speed variation (three seeds), against its own task uncontrolled", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.figures, "angle_domain_trials.png"), dpi=130)


if __name__ == "__main__":
    main()
