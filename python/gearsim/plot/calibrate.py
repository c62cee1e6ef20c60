"""gearsim calibrate: the best cost and the best point's parameters over the evaluations (Figure 18)."""

import json
import os

import numpy as np

from .common import COLUMN_IN, legend_below, new_figure, pyplot

STAGE_COLOR = {"initial": "0.6", "global": "tab:orange", "local": "tab:blue", "jacobian": "tab:green"}


def read_journal(d):
    """The evaluations of evaluations.jsonl (its first line is the fit's key)."""
    evals = []
    path = os.path.join(d, "evaluations.jsonl")
    if os.path.exists(path):
        with open(path) as f:
            for i, line in enumerate(f):
                if i == 0:
                    continue
                try:
                    evals.append(json.loads(line))
                except ValueError:
                    break
    return evals


def best_points(hist, evals):
    """The best point after each search evaluation: the journal entry whose cost is the best cost so
    far (the journal holds each distinct point once, so it cannot be indexed by evaluation)."""
    by_cost = {}
    for e in evals:
        by_cost.setdefault(e["cost"], e["x"])
    track = [by_cost.get(h) for h in hist]
    if any(x is None for x in track):
        return None
    return np.array(track, dtype=float)


def fig18_convergence(cal, d, out):
    plt = pyplot()
    c = cal["calibration"]
    hist = [float(v) for v in c["best_cost_history"]]
    st = c["stages"]
    g, l = st["global"]["evaluations"], st["local"]["evaluations"]
    jac = st.get("jacobian", {}).get("evaluations", 0)
    total = c.get("evaluations", len(hist) + jac)
    search = len(hist)  # the initial point, the global and the local stage: the cost history's length
    spans = [("initial", 1, 1, "initial point"), ("global", 2, 1 + g, f"global stage (CRS2), {g}"),
             ("local", 2 + g, 1 + g + l, f"local stage (BOBYQA), {l}"),
             ("jacobian", search + 1, search + jac, f"Jacobian at the optimum, {jac}")]
    keys = list(c["parameters"])
    track = best_points(hist, read_journal(d))
    fig, axes = new_figure(COLUMN_IN, 4.4, 2, 1, sharex=True)
    handles = []
    n = np.arange(1, search + 1)
    for ax in axes:
        for stage, a, b, label in spans:
            if b >= a:
                h = ax.axvspan(a - 0.5, b + 0.5, color=STAGE_COLOR[stage], alpha=0.14, lw=0, label=label)
                if ax is axes[0]:
                    handles.append(h)
    ax = axes[0]
    line, = ax.semilogy(n, np.maximum(hist, 1e-16), color="k", lw=1.1, drawstyle="steps-post",
                        label="best cost so far")
    handles.insert(0, line)
    ax.set_ylabel("cost [-]")
    ax.set_title(f"(a) best cost: {c['cost_initial']:.3g} at the start, {c['cost']:.3g} fitted")
    ax = axes[1]
    if track is not None:
        for j, k in enumerate(keys):
            p = c["parameters"][k]
            lo, hi = p["min"], p["max"]
            if p["scale"] == "log":
                u = (np.log(track[:, j]) - np.log(lo)) / (np.log(hi) - np.log(lo))
            else:
                u = (track[:, j] - lo) / (hi - lo)
            handles.append(ax.plot(n, u, lw=1.1, drawstyle="steps-post", label=k)[0])
    else:
        ax.text(0.5, 0.5, "evaluations.jsonl does not hold the best points", transform=ax.transAxes,
                ha="center", va="center")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlim(0.5, total + 0.5)
    ax.set_ylabel("position in [min, max] [-]")
    ax.set_xlabel("evaluation [-]")
    ax.set_title("(b) the best point's parameters" + (" (log scale where asked)" if any(
        c["parameters"][k]["scale"] == "log" for k in keys) else ""))
    legend_below(fig, handles, ncol=1)
    replay = ""
    if track is not None and len(read_journal(d)) != total:
        replay = (f" The journal holds {len(read_journal(d))} distinct points: a point asked twice is computed once, "
                  "and a resumed fit's journal holds the earlier runs' points too.")
    out.save(fig, "fig18_calibration",
             f"The calibration's {total} evaluations, as the CLI counts them: 1 initial, {g} global (CRS2), {l} local "
             f"(BOBYQA) and {jac} for the Jacobian at the optimum (central differences, which do not move the best "
             "point): (a) the best cost so far, (b) where the best point's parameters lie within their bounds."
             + replay)


def draw(folder, out):
    if not folder.summary["calibration"].get("best_cost_history"):
        out.skip("fig18_calibration", f"{folder.dir}: the calibration has no cost history (no evaluation ran)")
        return
    fig18_convergence(folder.summary, folder.dir, out)
