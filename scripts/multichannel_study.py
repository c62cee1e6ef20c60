#!/usr/bin/env python3
"""The multi-channel study of docs/multichannel.md: on the weakly coupled two-stage example and
its strongly coupled variant, parallel against joint channels against the motor's torque alone,
and the true DTE against encoders of 1024, 4096, 2^20 and 2^24 counts. Each case is one
`gearsim run` of 10 trials; the tables (markdown) go to stdout and the figure to --figure.

    python3 scripts/multichannel_study.py build/release/gearsim [--work DIR] [--figure PNG] [--jobs 2]
"""

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
EXAMPLES = {
    "weak": os.path.join(SRC, "configs", "examples", "two_stage_learning.yaml"),
    "coupled": os.path.join(SRC, "configs", "examples", "two_stage_coupled.yaml"),
}
LOA = "learning.channels=[{actuator: loa1, feedback_mesh: stage1}, {actuator: loa2, feedback_mesh: stage2}]"
TORQUES = "learning.channels=[{actuator: motor, feedback_mesh: stage1}, {actuator: aux2, feedback_mesh: stage2}]"
MOTOR = "learning.channels=[{actuator: motor, feedback_mesh: stage1}]"
AT_MESH_FREQUENCY = "learning.gain_frequency_Hz=167"  # stage 2's mesh frequency at 1000 rpm


def cases():
    """(example, label, --set values)."""
    out = []
    for ex in EXAMPLES:
        for chans, name, extra in ((LOA, "line of action", []), (TORQUES, "torques", [AT_MESH_FREQUENCY])):
            for co in ("parallel", "joint"):
                out.append((ex, f"{name}, {co}", [chans, "learning.coordination=" + co] + extra))
        for co in ("parallel", "joint"):  # parallel: it learns from stage 1 alone; joint: from both
            out.append((ex, f"motor torque alone, {co}", [MOTOR, "learning.coordination=" + co, AT_MESH_FREQUENCY]))
        # encoders on each example's own channels, joint
        name, base = (("torques", [TORQUES, "learning.coordination=joint", AT_MESH_FREQUENCY]) if ex == "coupled" else
                      ("line of action", [LOA, "learning.coordination=joint"]))
        for counts in (1024, 4096, 1 << 20, 1 << 24):
            spelt = f"2^{counts.bit_length() - 1}" if counts > 4096 else str(counts)
            out.append((ex, f"{name}, joint, encoders {spelt}", base + ["measurement.dte=encoders",
                                                                       f"measurement.encoders.counts_per_rev={counts}"]))
    return out


def run_case(gearsim, work, i, case):
    ex, label, sets = case
    out = os.path.join(work, f"case{i:02d}")
    args = [gearsim, "run", EXAMPLES[ex], "--out", out, "--force", "--format", "csv"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return json.load(open(os.path.join(out, "summary.json")))


def row_of(summary):
    mc = summary["multichannel"]
    trials = summary["trials"]
    sel = summary["selected"]["tradeoff"]["trial"]
    base = {m["name"]: m for m in trials[0]["meshes"]}
    pick = {m["name"]: m for m in trials[sel]["meshes"]} if sel > 0 else base
    red = {}
    for mesh in mc["meshes"]:
        b, p = base[mesh], pick[mesh]
        red[mesh] = dict(force=100 * (b["mesh_force_ac_rms_kN"] - p["mesh_force_ac_rms_kN"]) / b["mesh_force_ac_rms_kN"],
                         dte=100 * (b["dte_ac_rms_um"] - p["dte_ac_rms_um"]) / b["dte_ac_rms_um"],
                         loss0=b["contact_loss_pct"], loss=p["contact_loss_pct"])
    box = max((c["amplitude_active_pct"] for c in trials[sel]["channels"]), default=0.0) if sel > 0 else 0.0
    step = max((c["increment_active_pct"] for c in trials[sel]["channels"]), default=0.0) if sel > 0 else 0.0
    return dict(pick=sel, rejected=len(summary["rejected"]), meshes=red, box=box, step=step,
                worst=min(r["force"] for r in red.values()))


def table(rows):
    lines = ["| case | pick | stage1 F / DTE [%] | stage1 loss [%] | stage2 F / DTE [%] | stage2 loss [%] | "
             "worst mesh F [%] | rejected | at amplitude / increment bound [%] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for label, r in rows:
        m1, m2 = r["meshes"]["stage1"], r["meshes"]["stage2"]
        lines.append(f"| {label} | {r['pick']} | {m1['force']:+.1f} / {m1['dte']:+.1f} | {m1['loss0']:.2f} → "
                     f"{m1['loss']:.2f} | {m2['force']:+.1f} / {m2['dte']:+.1f} | {m2['loss0']:.2f} → {m2['loss']:.2f} | "
                     f"{r['worst']:+.1f} | {r['rejected']} | {r['box']:.2f} / {r['step']:.2f} |")
    return "\n".join(lines)


def figure(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    exs = list(EXAMPLES)
    fig, axes = plt.subplots(len(exs), 1, figsize=(6.8, 2.7 * len(exs) + 0.4), squeeze=False)
    for ax, ex in zip(axes[:, 0], exs):
        rows = [(label, r) for (e, label), r in results if e == ex]
        y = np.arange(len(rows))
        for k, (mesh, color) in enumerate((("stage1", "tab:blue"), ("stage2", "tab:orange"))):
            v = [r["meshes"][mesh]["force"] for _, r in rows]
            ax.barh(y + (k - 0.5) * 0.38, v, height=0.36, color=color, label=f"{mesh} mesh-force AC RMS reduction")
        ax.axvline(0, color="k", lw=0.6)
        ax.set_yticks(y)
        ax.set_yticklabels([label for label, _ in rows], fontsize=7)
        ax.invert_yaxis()
        ax.set_title({"weak": "two_stage_learning.yaml (weakly coupled)",
                      "coupled": "two_stage_coupled.yaml (strongly coupled)"}[ex], loc="left", fontsize=9)
        ax.set_xlabel("reduction at the trade-off trial [%]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(axis="x", alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=7, frameon=False)
    fig.savefig(path, dpi=150)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("gearsim")
    ap.add_argument("--work", help="keep the runs here (default: a temporary folder)")
    ap.add_argument("--figure", default=os.path.join(SRC, "docs", "figures", "multichannel_study.png"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    cs = cases()
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        summaries = list(pool.map(lambda ic: run_case(a.gearsim, work, *ic), enumerate(cs)))
    results = [((ex, label), row_of(s)) for (ex, label, _), s in zip(cs, summaries)]
    for ex in EXAMPLES:
        print(f"\n### {os.path.basename(EXAMPLES[ex])}\n")
        print(table([(label, r) for (e, label), r in results if e == ex]))
    figure(results, a.figure)
    print(f"\nfigure: {a.figure}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
