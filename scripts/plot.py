#!/usr/bin/env python3
"""Draw the paper's figures (2-12) from gearsim output folders, and write the report.

    python3 scripts/plot.py DIR... [--out FIGDIR] [--report]

Each DIR is recognised by its summary.json ("command": run, run --no-rollback, ablate,
compare, perturb, sweep, calibrate). Figures are written as PNG and PDF into FIGDIR (default: out/figures).
With --report, FIGDIR/report.md sets the paper's Table 1, Table 2 and the section 3.5 and
3.6 figures beside ours, with the differences, and embeds the figures.
"""

import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:  # CSV traces still work without it
    h5py = None

# the paper's published figures, for the report and the reference marks: from the one data
# file the C++ code embeds too (data/reference.json)
def load_paper(path=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "reference.json")):
    with open(path) as f:
        ref = json.load(f)["paper"]
    row = lambda m: (m["dte_ac_rms_um"], m["mesh_force_ac_rms_kN"], m["contact_loss_pct"], m["reengagements"])
    short = lambda m: {"dte": m["dte_ac_rms_um"], "force": m["mesh_force_ac_rms_kN"], "loss": m["contact_loss_pct"],
                       "reeng": m["reengagements"], **({"trial": m["trial"]} if "trial" in m else {})}
    t1, t2, s35, s36 = ref["table1"], ref["table2"], ref["section_3_5"], ref["section_3_6"]
    return {
        "table1": {"baseline": short(t1["baseline"]), "tradeoff": short(t1["tradeoff"]),
                   "dte_reduction": t1["dte_reduction_pct"], "force_reduction": t1["force_reduction_pct"],
                   "rejected_trials": t1.get("rejected_trials")},
        "table2": {k: row(v) for k, v in t2.items() if k not in ("pid", "cf_ilc")},
        "pid": row(t2["pid"]),
        "cf_ilc_table2": row(t2["cf_ilc"]),
        "norollback_terminal": row(s35["norollback_terminal"]),
        "cfilc_terminal": row(s35["cfilc_terminal"]),
        "perturb": {"dte_mean": s36["dte_suppression_pct"]["mean"], "dte_median": s36["dte_suppression_pct"]["median"],
                    "dte_q1": s36["dte_suppression_pct"]["q1"], "dte_q3": s36["dte_suppression_pct"]["q3"],
                    "force_mean": s36["force_suppression_pct"]["mean"],
                    "force_median": s36["force_suppression_pct"]["median"],
                    "force_q1": s36["force_suppression_pct"]["q1"], "force_q3": s36["force_suppression_pct"]["q3"],
                    "both_positive": s36["both_positive"], "dte_nonnegative": s36["dte_nonnegative"],
                    "force_nonnegative": s36["force_nonnegative"],
                    "loss_median": s36["selected_contact_loss_pct_median"],
                    "reeng_median": s36["selected_reengagements_median"],
                    "unsafe_executed": s36["unsafe_executed"], "unsafe_retained": s36["unsafe_retained"],
                    "norollback_unsafe_executed": s36["norollback_unsafe_executed"],
                    "fallback": s36["fallback_to_baseline"]},
    }


PAPER = load_paper()

plt.rcParams.update({"figure.dpi": 100, "savefig.dpi": 150, "font.size": 10, "axes.grid": True,
                     "grid.alpha": 0.3, "legend.fontsize": 9})


# ---------------------------------------------------------------- reading outputs

def load_summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def kind_of(summary):
    cmd = summary.get("command", "")
    if cmd.startswith("run"):
        return "norollback" if ("no-rollback" in cmd or summary.get("rollback") is False) else "run"
    return cmd


class Traces:
    """Trace groups of a run or compare folder, from trace.h5 or the CSV files."""

    COLUMNS = {"t": "t_s", "x_rel": "x_rel_m", "F_mesh": "F_mesh_N", "F_c": "F_c_N", "omega_avg": "omega_avg_rad_per_s",
               "I_c": "I_c", "a_ctrl": "a_ctrl_rad_per_s2"}

    def __init__(self, d):
        self.dir = d
        self.h5 = os.path.join(d, "trace.h5")
        self.u_exec = None
        self.groups = {}
        if os.path.exists(self.h5):
            if h5py is None:
                raise SystemExit("plot.py: h5py is needed to read " + self.h5)
            with h5py.File(self.h5, "r") as f:
                for name, g in f.items():
                    if isinstance(g, h5py.Group):
                        self.groups[name] = {k: np.asarray(g[k]) for k in self.COLUMNS if k in g}
                if "u_exec" in f:
                    self.u_exec = np.asarray(f["u_exec"])
        else:
            for fn in os.listdir(d):
                if fn.endswith(".csv") and not fn.endswith("_events.csv") and fn not in ("u_exec.csv", "cases.csv"):
                    data = np.genfromtxt(os.path.join(d, fn), delimiter=",", names=True)
                    self.groups[fn[:-4]] = {k: np.asarray(data[c]) for k, c in self.COLUMNS.items()
                                            if c in data.dtype.names}
            u = os.path.join(d, "u_exec.csv")
            if os.path.exists(u):
                self.u_exec = np.genfromtxt(u, delimiter=",", skip_header=1)[:, 1:].T


def save(fig, out, name, written):
    fig.tight_layout()
    for ext in ("png", "pdf"):
        path = os.path.join(out, f"{name}.{ext}")
        fig.savefig(path)
        written.append(path)
    plt.close(fig)


def window_mask(t, a, b):
    return (t >= a - 1e-9) & (t <= b + 1e-9)


# ---------------------------------------------------------------- run: Figures 2-6

def setup_of(summary):
    """The task profile and the windows a run used (summaries before 0.2.0: the paper's)."""
    s = summary.get("setup", {})
    w = s.get("windows", {})
    return (s.get("task_profile", "three_stage"), w.get("mid_start_s", 0.40), w.get("mid_end_s", 0.60),
            w.get("steady_start_s", 1.0))


PROFILE_TITLE = {"three_stage": "The three-stage variable-speed task", "constant": "The constant-speed task",
                 "table": "The tabulated speed profile"}


def fig2_task(run, tr, out, written):
    g = tr.groups["baseline"]
    t, w = g["t"], g["omega_avg"] * 60 / (2 * np.pi)
    profile, mid_a, mid_b, steady = setup_of(run)
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(t, w, color="k", lw=1.5, label="prescribed mean speed")
    ax.axvspan(mid_a, mid_b, color="tab:orange", alpha=0.25, label=f"mid-transient window {mid_a:.2f}-{mid_b:.2f} s")
    ax.axvspan(steady, t[-1], color="tab:blue", alpha=0.12, label=f"steady window t >= {steady:.2f} s")
    lw = run.get("setup", {}).get("learning_window")
    handles, labels = ax.get_legend_handles_labels()
    if lw:
        # the raised-cosine window on its own axis (0 .. 1), its ramps as drawn
        a0, a1, r = lw["start_s"], lw["end_s"], lw["ramp_s"]
        ax2 = ax.twinx()
        tw = np.linspace(0, t[-1], 2001)
        w_ = np.where((tw >= a0) & (tw <= a1), 1.0, 0.0)
        up, down = (tw >= a0) & (tw < a0 + r), (tw > a1 - r) & (tw <= a1)
        if r > 0:
            w_[up] = 0.5 * (1 - np.cos(np.pi * (tw[up] - a0) / r))
            w_[down] = 0.5 * (1 - np.cos(np.pi * (a1 - tw[down]) / r))
        line, = ax2.plot(tw, w_, color="tab:green", lw=1.2, ls="--")
        ax2.set_ylim(0, 1.8)
        ax2.set_ylabel("learning window w [-]", color="tab:green")
        ax2.grid(False)
        handles.append(line)
        labels.append(f"learning window w (support {a0:g}-{a1:g} s, plateau {a0 + r:g}-{a1 - r:g} s)")
    ax.legend(handles, labels, loc="upper right", fontsize=8)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("mean speed [rpm]")
    ax.set_title(f"{PROFILE_TITLE.get(profile, profile)} and evaluation windows")
    ax.legend(loc="upper right")
    save(fig, out, "fig02_task", written)


def learning_rows(run):
    return [t for t in run["trials"] if t.get("trial", 0) >= 1]


def fig3_improvement(run, out, written):
    rows = learning_rows(run)
    j = [r["trial"] for r in rows]
    acc = [r["accepted"] for r in rows]
    sel = run["selected"]["tradeoff"]["trial"]
    keys = [("I_dte_rms_pct", "(a) DTE AC RMS improvement [%]"),
            ("I_mesh_force_rms_pct", "(b) mesh-force AC RMS improvement [%]"),
            ("I_dte_p2p_pct", "(c) DTE peak-to-peak improvement [%]"),
            ("I_mesh_force_p2p_pct", "(d) mesh-force peak-to-peak improvement [%]")]
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    if not rows:
        return  # a run without learning trials has nothing to draw here
    for ax, (k, title) in zip(axes.flat, keys):
        v = [r[k] for r in rows]
        # the line joins the trials that were kept; a rejected one was rolled back
        ax.plot([a for a, ok in zip(j, acc) if ok], [b for b, ok in zip(v, acc) if ok], "-", color="tab:blue", lw=1)
        ax.plot([a for a, ok in zip(j, acc) if ok], [b for b, ok in zip(v, acc) if ok], "o", color="tab:blue",
                label="accepted")
        ax.plot([a for a, ok in zip(j, acc) if not ok], [b for b, ok in zip(v, acc) if not ok], "x", color="tab:red",
                ms=9, mew=2, label="rejected (rolled back)")
        if sel > 0:
            ax.plot([sel], [rows[sel - 1][k]], "s", mfc="none", mec="k", ms=12, label=f"trade-off (trial {sel})")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel("improvement [%]")
    for ax in axes[1]:
        ax.set_xlabel("learning trial j")
    axes[0, 0].legend(loc="lower right", fontsize=8)
    fig.suptitle("Mid-window metrics over the bounded force-learning trials (line: the kept trials)")
    save(fig, out, "fig03_improvement", written)


def input_rate_rms(u, fs, steady_start=1.0):
    k0 = int(round(steady_start * fs))
    du = np.diff(u) * fs
    return float(np.sqrt(np.mean(du[k0 - 1:] ** 2)))


def rate_of(tr):
    """The sampling rate of a run's traces, from its time grid."""
    t = tr.groups["baseline"]["t"]
    return 1.0 / (t[1] - t[0]) if len(t) > 1 else 10000.0


def fig4_cost(run, tr, out, written):
    rows = learning_rows(run)
    if not rows:
        return
    fs = rate_of(tr)
    j = np.array([r["trial"] for r in rows])
    s = np.array([r["S_RMS"] for r in rows])
    hf = np.array([r["u_hf_rms_kN"] for r in rows]) * 1e3  # N: the kN scale piles the trials at zero
    cu = np.array([r["C_u"] for r in rows])
    steady = setup_of(run)[3]
    rate = np.array([input_rate_rms(tr.u_exec[r["trial"]], fs, steady) for r in rows]) if tr.u_exec is not None else None
    acc = np.array([bool(r["accepted"]) for r in rows], dtype=bool)
    sel = run["selected"]["tradeoff"]["trial"]
    panels = [(hf, "high-frequency input RMS u_HF [N]", "(a) against the input's high-frequency content"),
              (rate, f"input-rate RMS, t >= {steady:g} s [kN/s]", "(b) against the input's rate"),
              (cu, "C_u = 0.6 u_HF/max + 0.4 jerk/max [-]", "(c) against the combined input cost")]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), sharey=True)
    for ax, (x, label, title) in zip(axes, panels):
        if x is None:
            ax.set_visible(False)
            continue
        ax.plot(x[acc], s[acc], "o", color="tab:blue", label="accepted")
        ax.plot(x[~acc], s[~acc], "x", color="tab:red", ms=9, mew=2, label="rejected")
        for xi, si, ji in zip(x, s, j):
            ax.annotate(str(ji), (xi, si), textcoords="offset points", xytext=(5, -10), fontsize=8)
        if sel > 0:
            ax.plot([x[sel - 1]], [s[sel - 1]], "o", mfc="none", mec="k", ms=16, mew=1.5, label=f"trade-off (trial {sel})")
        ax.margins(0.15)
        ax.set_xlabel(label)
        ax.set_title(title, fontsize=10)
    # the early trials' u_HF is a thousandth of the late ones': a log axis keeps them apart
    if hf.min() > 0 and hf.max() / hf.min() > 100:
        axes[0].set_xscale("log")
        axes[0].set_xlabel("high-frequency input RMS u_HF [N] (log)")
    axes[0].set_ylabel("mid-window score S_RMS [%]")
    axes[0].legend(loc="lower right", fontsize=8)
    note = ""
    if (~acc).any() and cu[~acc].max() > 1.0:
        note = "\n(a rejected trial's C_u can exceed 1: its measures are divided by the kept trials' largest)"
    fig.suptitle("Performance against input cost, the trade-off selection" + note, fontsize=10)
    save(fig, out, "fig04_cost", written)


def fig5_overlay(run, tr, out, written):
    if "tradeoff" not in tr.groups:
        return
    b, c = tr.groups["baseline"], tr.groups["tradeoff"]
    _, mid_a, mid_b, _ = setup_of(run)
    m = window_mask(b["t"], mid_a, mid_b)
    sel = run["selected"]["tradeoff"]["trial"]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, key, scale, label in ((axes[0], "x_rel", 1e6, "DTE AC [µm]"), (axes[1], "F_mesh", 1e-3, "mesh-force AC [kN]")):
        for g, name, col in ((b, "baseline (no control)", "0.4"), (c, f"CF-ILC trade-off (trial {sel})", "tab:blue")):
            y = g[key][m] * scale
            ax.plot(g["t"][m], y - y.mean(), color=col, lw=1, label=name)
        ax.set_ylabel(label)
        ax.legend(loc="upper right")
    axes[0].set_title("(a) DTE AC response", fontsize=10)
    axes[1].set_title("(b) mesh-force AC response", fontsize=10)
    axes[1].set_xlabel("time t [s]")
    fig.suptitle("Mid-window overlays, baseline against trade-off")
    save(fig, out, "fig05_overlay", written)


def fig6_input(run, tr, out, written):
    if tr.u_exec is None:
        return
    sel = run["selected"]["tradeoff"]["trial"]
    u = tr.u_exec[sel]
    fs = rate_of(tr)
    t = np.arange(len(u)) / fs
    du = np.concatenate([[0.0], np.diff(u)])
    jerk = np.concatenate([[0.0, 0.0], (u[2:] - 2 * u[1:-1] + u[:-2]) * fs * fs])
    _, _, _, steady_start = setup_of(run)
    steady = (t >= steady_start) & (t <= steady_start + 0.1)
    fig, axes = plt.subplots(3, 2, figsize=(11, 8))
    series = [(u, "equivalent force u [kN]"), (du, "increment u[k] - u[k-1] [kN]"), (jerk, "jerk [kN/s²]")]
    tags = ["(a)", "(b)", "(c)", "(d)", "(e)", "(f)"]
    for i, (y, label) in enumerate(series):
        axes[i, 0].plot(t, y, lw=0.7, color="tab:blue")
        axes[i, 0].set_title(f"{tags[2 * i]} full trial", fontsize=10)
        axes[i, 1].plot(t[steady], y[steady], lw=0.9, color="tab:blue")
        axes[i, 1].set_title(f"{tags[2 * i + 1]} steady-window detail {steady_start:.2f}-{steady_start + 0.1:.2f} s", fontsize=10)
        for ax in axes[i]:
            ax.set_ylabel(label)
    bounds = run.get("input_bounds", {})
    for ax in axes[0]:
        for v in (bounds.get("u_max_kN"), bounds.get("u_min_kN")):
            if v is not None:
                ax.axhline(v, color="tab:red", ls="--", lw=0.8)
    for ax in axes[1]:
        for v in (bounds.get("du_max_kN"),):
            if v is not None:
                ax.axhline(v, color="tab:red", ls="--", lw=0.8)
                ax.axhline(-v, color="tab:red", ls="--", lw=0.8)
    for ax in axes[2]:
        ax.set_xlabel("time t [s]")
    fig.suptitle(f"Input of the trade-off trial {sel} (dashed: the bounds)")
    save(fig, out, "fig06_input", written)


# ---------------------------------------------------------------- ablate: Figures 7-8

ABL_ORDER = ["full", "no_backlash", "no_contact_nonlinearity", "no_tvms", "no_contact_damping",
             "no_speed_resistance", "combined_removal"]
ABL_SHORT = ["full", "no\nbacklash", "no contact\nnonlin.", "no\nTVMS", "no contact\ndamping", "no speed\nresist.",
             "combined\nremoval"]


def fig7_ablation(abl, out, written, cmp=None):
    """Table 2 as bars: ours beside the paper's, the PID and CF-ILC rows from a compare folder."""
    cases = abl["cases"]
    keys = [("dte_ac_rms_um", "(a) DTE AC RMS [µm]", 0), ("mesh_force_ac_rms_kN", "(b) mesh-force AC RMS [kN]", 1),
            ("contact_loss_pct", "(c) contact-loss rate [%]", 2), ("reengagements", "(d) re-engagements [-]", 3)]
    rows = list(ABL_ORDER)
    labels = list(ABL_SHORT)
    ours_of = {c: cases[c] for c in ABL_ORDER}
    if cmp:
        for k, lab in (("pid", "traditional\nPID"), ("cf_ilc", "CF-ILC\ntrade-off")):
            rows.append(k)
            labels.append(lab)
            ours_of[k] = cmp["controllers"][k]
    paper_of = dict(PAPER["table2"])
    paper_of["pid"], paper_of["cf_ilc"] = PAPER["pid"], PAPER["cf_ilc_table2"]
    x = np.arange(len(rows))
    fig, axes = plt.subplots(2, 2, figsize=(13, 7.5))
    for ax, (k, title, pi) in zip(axes.flat, keys):
        ours = np.array([ours_of[c][k] for c in rows], dtype=float)
        paper = np.array([paper_of[c][pi] for c in rows], dtype=float)
        colors = [("tab:orange" if ours_of[c].get("vibro_impact") else CTRL_COLOR.get(c, "tab:blue")) for c in rows]
        ax.bar(x - 0.2, ours, 0.4, color=colors)
        ax.bar(x + 0.2, paper, 0.4, color="0.75")
        # a zero is drawn, not left out: a short tick at the axis
        top = max(ours.max(), paper.max())
        for xi, v in zip(x - 0.2, ours):
            if v == 0:
                ax.plot([xi - 0.15, xi + 0.15], [0, 0], color="k", lw=2)
                ax.text(xi, 0.02 * top, "0", ha="center", va="bottom", fontsize=7)
        for xi, v in zip(x + 0.2, paper):
            if v == 0:
                ax.plot([xi - 0.15, xi + 0.15], [0, 0], color="0.4", lw=2)
        # the vibro-impact rows: their spread between the tolerances and the tightened ones
        for xi, c in zip(x - 0.2, rows):
            chk = ours_of[c].get("check")
            if chk:
                tight = {name: m["tight_value"] for name, m in chk["metrics"].items()}
                if k in tight and ours_of[c].get("vibro_impact"):
                    ax.errorbar([xi], [0.5 * (ours_of[c][k] + tight[k])], yerr=[[abs(ours_of[c][k] - tight[k]) / 2]],
                                color="k", capsize=4, lw=1)
        ax.set_xticks(x)
        ax.set_xticklabels(labels, fontsize=8)
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(title.split(") ")[1])
    from matplotlib.patches import Patch
    handles = [Patch(color="tab:blue", label="gearsim"), Patch(color="tab:orange", label="gearsim, vibro-impact row "
                                                                                          "(only the regime is meaningful)"),
               Patch(color="0.75", label="paper (Table 2)")]
    if cmp:
        handles[1:1] = [Patch(color=CTRL_COLOR["pid"], label="gearsim, traditional PID")]
    if any(ours_of[c].get("check") for c in rows):
        handles.append(plt.Line2D([], [], color="k", marker="_", label="spread under tightened tolerances (--check)"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    fig.suptitle("Uncontrolled ablations against the paper's Table 2" + (", with the PID and CF-ILC rows" if cmp else ""))
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"fig07_ablation.{ext}"))
        written.append(os.path.join(out, f"fig07_ablation.{ext}"))
    plt.close(fig)


def fig8_map(abl, out, written, cmp=None):
    """The ablation cases on the DTE - mesh-force plane, each joined to the paper's point of the
    same case; coinciding points share one label."""
    cases = abl["cases"]
    pts = [(cases[c]["dte_ac_rms_um"], cases[c]["mesh_force_ac_rms_kN"], short.replace("\n", " "),
            "tab:orange" if cases[c].get("vibro_impact") else "tab:blue", PAPER["table2"][c][:2])
           for c, short in zip(ABL_ORDER, ABL_SHORT)]
    if cmp:
        cf = cmp["controllers"]["cf_ilc"]
        pts.append((cf["dte_ac_rms_um"], cf["mesh_force_ac_rms_kN"], "CF-ILC trade-off", CTRL_COLOR["cf_ilc"],
                    PAPER["cf_ilc_table2"][:2]))

    def groups(points, rel=0.004):
        """Points within rel of each other in both coordinates, their labels joined."""
        out_ = []
        for p in points:
            for g in out_:
                if abs(g[0] - p[0]) <= rel * g[0] and abs(g[1] - p[1]) <= rel * g[1]:
                    g[2].append(p[2])
                    break
            else:
                out_.append([p[0], p[1], [p[2]], p[3]])
        return out_

    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, zoom in ((axes[0], False), (axes[1], True)):
        shown = [p for p in pts if not zoom or p[0] < 30]
        for p in shown:
            ax.plot([p[0], p[4][0]], [p[1], p[4][1]], color="0.6", lw=0.8, ls=":", zorder=1)
            ax.plot(p[4][0], p[4][1], "+", color="0.45", ms=11, mew=1.5, zorder=2)
            ax.plot(p[0], p[1], "o", color=p[3], ms=7, zorder=3)
        for i, g in enumerate(sorted(groups(shown), key=lambda g: g[1])):
            if not zoom and g[0] < 30:
                continue  # the cluster is labelled in (b)
            lo, hi = min(p[0] for p in shown), max(p[0] for p in shown)
            right = hi > lo and (g[0] - lo) / (hi - lo) > 0.8  # near the right edge: the label goes left
            ax.annotate(" / ".join(g[2]), (g[0], g[1]), textcoords="offset points", xytext=(-8 if right else 8, -4),
                        ha="right" if right else "left", fontsize=8, color="tab:orange" if g[3] == "tab:orange" else "k")
        ax.set_xlabel("DTE AC RMS [µm]")
        ax.set_ylabel("mesh-force AC RMS [kN]")
        ax.margins(0.12)
    axes[0].plot([], [], "o", color="tab:blue", label="gearsim")
    axes[0].plot([], [], "o", color="tab:orange", label="gearsim, vibro-impact row")
    axes[0].plot([], [], "+", color="0.45", ms=11, mew=1.5, ls=":", label="paper (Table 2), joined to the same case")
    axes[0].legend(loc="upper left", fontsize=8)
    axes[0].set_title("(a) the whole range (the cluster below 30 µm: see b)", fontsize=10)
    axes[1].set_title("(b) the cluster near the nominal response (DTE < 30 µm)", fontsize=10)
    fig.suptitle("DTE and mesh-force AC RMS of the ablation cases")
    save(fig, out, "fig08_metric_map", written)


# ---------------------------------------------------------------- compare: Figure 9

CTRL_ORDER = ["no_control", "pid", "incremental_pid", "cf_ilc"]
CTRL_COLOR = {"no_control": "0.35", "pid": "tab:purple", "incremental_pid": "tab:green", "cf_ilc": "tab:blue"}
CTRL_LABEL = {"no_control": "no control", "pid": "traditional PID", "incremental_pid": "incremental PID",
              "cf_ilc": "CF-ILC"}


def fig9_compare(cmp, out, written):
    """Suppression against each controller's own cost: the PIDs' acceleration and speed-tracking
    error, CF-ILC's force against its bound."""
    c = cmp["controllers"]
    fig, axes = plt.subplots(1, 4, figsize=(15, 4), gridspec_kw={"width_ratios": [1.4, 1, 1, 0.8]})
    ax = axes[0]
    for k, m in zip(CTRL_ORDER, ["o", "s", "^", "D"]):
        ax.plot(c[k]["dte_suppression_pct"], c[k]["force_suppression_pct"], m, ms=9, color=CTRL_COLOR[k],
                label=CTRL_LABEL[k])
    ax.axhline(0, color="k", lw=0.6)
    ax.axvline(0, color="k", lw=0.6)
    ax.set_xlabel("DTE AC RMS suppression [%]")
    ax.set_ylabel("mesh-force AC RMS suppression [%]")
    ax.set_title("(a) suppression of both local metrics", fontsize=10)
    ax.legend(loc="lower right")
    pids = ["pid", "incremental_pid"]
    ax = axes[1]
    ax.bar([CTRL_LABEL[k] for k in pids], [c[k]["peak_accel_over_bound"] for k in pids],
           color=[CTRL_COLOR[k] for k in pids], width=0.5)
    ax.axhline(1.0, color="tab:red", ls="--", lw=1.2, label="bound", zorder=5)
    ax.set_ylim(0, 1.25)
    ax.set_ylabel("peak |a_PID| / bound [-]")
    ax.set_title(f"(b) PID acceleration (bound {cmp['accel_bound_rad_per_s2']:g} rad/s²)", fontsize=10)
    ax.legend(loc="upper right")
    ax = axes[2]
    dw = [c[k]["max_speed_deviation_rad_per_s"] * 60 / (2 * np.pi) for k in pids]
    ax.bar([CTRL_LABEL[k] for k in pids], dw, color=[CTRL_COLOR[k] for k in pids], width=0.5)
    ax.set_ylabel("max |omega_avg - task| [rpm]")
    ax.set_title("(c) the PIDs' cost: the mean speed moved off the task", fontsize=10)
    ax = axes[3]
    ax.bar(["CF-ILC"], [c["cf_ilc"]["peak_force_over_bound"]], color=CTRL_COLOR["cf_ilc"], width=0.4)
    ax.axhline(1.0, color="tab:red", ls="--", lw=1.2, label="bound", zorder=5)
    ax.set_xlim(-0.8, 0.8)
    ax.set_ylim(0, 1.25)
    ax.set_ylabel("peak |u| / bound [-]")
    ax.set_title(f"(d) CF-ILC force (bound {cmp['force_bound_kN']:g} kN)", fontsize=10)
    ax.legend(loc="upper right")
    fig.suptitle("Suppression against input cost under the nominal condition")
    save(fig, out, "fig09_compare", written)


# ---------------------------------------------------------------- perturb: Figures 10-12

def read_cases(d):
    with open(os.path.join(d, "cases.csv")) as f:
        rows = [r for r in csv.DictReader(f)]
    return [r for r in rows if not r["failure"]]


def fig10_distributions(per, rows, out, written):
    from matplotlib.ticker import MaxNLocator
    p = PAPER["perturb"]
    cols = [("dte_suppression_pct", "(a) DTE suppression [%]", False, p["dte_median"]),
            ("force_suppression_pct", "(b) mesh-force suppression [%]", False, p["force_median"]),
            ("selected_loss_pct", "(c) contact-loss rate, selected trial [%]", False, p["loss_median"]),
            ("selected_reeng", "(d) re-engagements, selected trial [-]", True, p["reeng_median"])]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for ax, (k, title, integer, paper_median) in zip(axes.flat, cols):
        v = np.array([float(r[k]) for r in rows])
        if integer:
            bins = np.arange(v.min() - 0.5, v.max() + 1.5, 1.0)
            ax.hist(v, bins=bins, color="tab:blue", alpha=0.8, edgecolor="white")
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        else:
            ax.hist(v, bins=20, color="tab:blue", alpha=0.8, edgecolor="white")
        med = float(np.median(v))
        ax.axvline(med, color="k", ls="--", lw=1, label=f"median {med:g}" if integer else f"median {med:.2f}")
        if paper_median is not None:
            ax.axvline(paper_median, color="tab:red", ls=":", lw=1.5, label=f"paper's median {paper_median:g}")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(title.split(") ")[1])
        ax.set_ylabel("cases")
        ax.legend(fontsize=8)
    fig.suptitle(f"Distributions over {len(rows)} paired perturbation cases")
    save(fig, out, "fig10_distributions", written)


def fig11_paired(per, rows, out, written):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, (b, s, label) in zip(axes, (("baseline_dte_um", "selected_dte_um", "DTE AC RMS [µm]"),
                                        ("baseline_force_kN", "selected_force_kN", "mesh-force AC RMS [kN]"))):
        x = np.array([float(r[b]) for r in rows])
        y = np.array([float(r[s]) for r in rows])
        lo, hi = min(x.min(), y.min()), max(x.max(), y.max())
        ax.plot([lo, hi], [lo, hi], color="k", lw=0.8, label="no change")
        ax.plot(x, y, "o", ms=4, color="tab:blue", alpha=0.7, label="case")
        ax.set_xlabel("uncontrolled baseline " + label)
        ax.set_ylabel("selected CF-ILC " + label)
        ax.legend(loc="upper left")
    axes[0].set_title("(a) DTE AC RMS: below the line is an improvement", fontsize=10)
    axes[1].set_title("(b) mesh-force AC RMS", fontsize=10)
    fig.suptitle("Paired same-perturbation comparison")
    save(fig, out, "fig11_paired", written)


def fig12_histogram(per, out, written):
    h = per["statistics"]["selected_trial_histogram"]
    keys = sorted(h, key=int)
    n = per["statistics"]["completed"]
    fig, ax = plt.subplots(figsize=(8, 3.8))
    ax.bar([int(k) - 0.2 for k in keys], [100.0 * h[k] / max(1, n) for k in keys], 0.4, color="tab:blue",
           label=f"gearsim ({n} cases)")
    # the paper names four trials of its 100 cases (the rest unreported)
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "reference.json")) as f:
        ph = json.load(f)["paper"]["section_3_6"]["selected_trial_histogram"]
    ax.bar([int(k) + 0.2 for k in ph], [float(v) for v in ph.values()], 0.4, color="0.75",
           label="paper (100 cases; trials 4-7 reported)")
    # every trial ticked: the mode must carry its number (a locator ticked only even ones)
    ax.set_xticks(range(0, max(int(k) for k in list(keys) + list(ph)) + 1))
    ax.set_xlabel("selected trade-off trial (0: fell back to the baseline)")
    ax.set_ylabel("share of the cases [%]")
    ax.legend(fontsize=8)
    ax.set_title("Selected trade-off trials over the perturbation batch")
    save(fig, out, "fig12_selected_trials", written)


# ---------------------------------------------------------------- the report

def fmt(v, nd):
    """A number with nd decimals; a value that rounds to zero is 0, never -0."""
    t = f"{v:.{nd}f}"
    return t[1:] if t.startswith("-") and float(t) == 0 else t


def fmt_diff(v, nd):
    """A signed difference (ours - paper), with the same zero rule."""
    t = fmt(v, nd)
    return t if t.startswith("-") or float(t) == 0 else "+" + t


def report(found, out, written):
    L = ["# gearsim against the paper", "",
         "Generated by `scripts/plot.py --report` from the output folders: "
         + ", ".join(f"`{d}` ({k})" for k, d in found["dirs"].items()) + ".", ""]
    # where each folder's numbers come from: the version, the build and the config
    L += ["| folder | command | gearsim | git commit | config | config hash |", "|---|---|---|---|---|---|"]
    for k, d in found["dirs"].items():
        sm = found[k]
        L.append(f"| `{d}` | {sm.get('command', k)} | {sm.get('gearsim_version', '?')} | "
                 f"{sm.get('invocation', {}).get('git_commit', 'not a checkout')[:12]} | `{sm.get('config_source', '?')}` | "
                 f"`{sm.get('config_hash', '?')}` |")
    L += ["", "Every *difference* below is ours minus the paper's.", ""]
    P = PAPER
    run = found.get("run")
    if run:
        b = run["trials"][0]
        sel = run["selected"]["tradeoff"]["trial"]
        t = run["trials"][sel] if sel > 0 else b
        L += ["## Table 1: baseline and trade-off CF-ILC", "",
              "| metric | paper baseline | ours | paper trade-off | ours | difference (trade-off) |",
              "|---|---|---|---|---|---|"]
        rows = [("DTE AC RMS (µm)", "dte", "dte_ac_rms_um", 2), ("Mesh-force AC RMS (kN)", "force", "mesh_force_ac_rms_kN", 3),
                ("Contact-loss rate (%)", "loss", "contact_loss_pct", 2), ("Re-engagements", "reeng", "reengagements", 0)]
        for name, pk, ok, nd in rows:
            pb, pt = P["table1"]["baseline"][pk], P["table1"]["tradeoff"][pk]
            L.append(f"| {name} | {fmt(pb, nd)} | {fmt(b[ok], nd)} | {fmt(pt, nd)} | {fmt(t[ok], nd)} | "
                     f"{fmt_diff(t[ok] - pt, nd)} |")
        rd = -t.get("I_dte_rms_pct", 0.0) if sel > 0 else 0.0
        rf = -t.get("I_mesh_force_rms_pct", 0.0) if sel > 0 else 0.0
        L += [f"| DTE AC RMS change (%) | | | {fmt(-P['table1']['dte_reduction'], 2)} | {fmt(rd, 2)} | "
              f"{fmt_diff(rd + P['table1']['dte_reduction'], 2)} |",
              f"| Mesh-force AC RMS change (%) | | | {fmt(-P['table1']['force_reduction'], 2)} | {fmt(rf, 2)} | "
              f"{fmt_diff(rf + P['table1']['force_reduction'], 2)} |",
              f"| Representative trial | | | {P['table1']['tradeoff']['trial']} | {sel} | |", ""]
        why = []
        for r_ in run["rejected"]:
            tr_ = run["trials"][r_]
            why.append(f"trial {r_} ({', '.join(tr_.get('failed_limits', [])) or 'a limit'})")
        prej = PAPER["table1"].get("rejected_trials")
        L += ["Rejected trials: " + (", ".join(why) or "none")
              + f"; unsafe candidates retained: {run['audit']['unsafe_retained']}.", ""]
        if prej is not None and prej != len(run["rejected"]):
            pb = P["table1"]["baseline"]
            dd = 100.0 * (b["dte_ac_rms_um"] / pb["dte"] - 1.0)
            df = 100.0 * (b["mesh_force_ac_rms_kN"] / pb["force"] - 1.0)
            dl = b["contact_loss_pct"] - pb["loss"]
            L += [f"The paper rejects {prej} candidates in its ten trials, this run {len(run['rejected'])}. The acceptance "
                  "limits test each trial's contact loss, re-engagements and peak force against the last accepted "
                  "trial's, so which candidates fail follows the plant they run on: the calibrated gear's baseline "
                  f"differs from the paper's by {fmt_diff(dd, 1)} % in DTE, {fmt_diff(df, 1)} % in mesh force and "
                  f"{fmt_diff(dl, 2)} pp in contact loss (Table 1 above), and its learning trajectory crosses the limits "
                  "at other trials. The learner, its gains and its limits are the paper's (docs/model.md); the "
                  "difference is the calibration's.", ""]
        term = run.get("terminal")
        if term:
            pc = P["cfilc_terminal"]
            L += ["| CF-ILC terminal state (the last kept trial) | paper | ours | difference |", "|---|---|---|---|",
                  f"| DTE AC RMS (µm) | {pc[0]:.3f} | {term['dte_ac_rms_um']:.3f} | {fmt_diff(term['dte_ac_rms_um'] - pc[0], 3)} |",
                  f"| Mesh-force AC RMS (kN) | {pc[1]:.3f} | {term['mesh_force_ac_rms_kN']:.3f} | "
                  f"{fmt_diff(term['mesh_force_ac_rms_kN'] - pc[1], 3)} |",
                  f"| Contact-loss rate (%) | {pc[2]:.3f} | {term['contact_loss_pct']:.3f} | "
                  f"{fmt_diff(term['contact_loss_pct'] - pc[2], 3)} |",
                  f"| Re-engagements | {pc[3]} | {term['reengagements']} | {term['reengagements'] - pc[3]:+d} |",
                  f"| Trial | - | {term['trial']} | |", ""]
        L += ["![Figure 2](fig02_task.png)", "", "![Figure 3](fig03_improvement.png)", "",
              "![Figure 4](fig04_cost.png)", "", "![Figure 5](fig05_overlay.png)", "", "![Figure 6](fig06_input.png)", ""]
    abl = found.get("ablate")
    if abl:
        L += ["## Table 2: ablations", "",
              "| case | DTE µm paper | ours | diff | F kN paper | ours | diff | loss % paper | ours | re-eng. paper | ours | converged |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for c in ABL_ORDER:
            o = abl["cases"][c]
            p = P["table2"][c]
            conv = "not checked"
            if "check" in o:
                conv = "yes" if o["check"]["all_converged"] else "no (regime only)"
            L.append(f"| {o['label']} | {p[0]:.2f} | {o['dte_ac_rms_um']:.2f} | {fmt_diff(o['dte_ac_rms_um'] - p[0], 2)} | "
                     f"{p[1]:.3f} | {o['mesh_force_ac_rms_kN']:.3f} | {fmt_diff(o['mesh_force_ac_rms_kN'] - p[1], 3)} | "
                     f"{p[2]:.2f} | {o['contact_loss_pct']:.2f} | {p[3]} | {o['reengagements']} | {conv} |")
        L += ["", "![Figure 7](fig07_ablation.png)", "", "![Figure 8](fig08_metric_map.png)", ""]
    cmp = found.get("compare")
    nr = found.get("norollback")
    if cmp or nr:
        L += ["## Section 3.5: actuation channels and the no-rollback comparator", ""]
    if cmp:
        c = cmp["controllers"]
        L += ["| controller | DTE µm | F kN | loss % | re-eng. | DTE supp. % | F supp. % | peak / bound | paper (DTE / F / loss / re-eng.) |",
              "|---|---|---|---|---|---|---|---|---|"]
        paper_row = {"pid": P["pid"], "cf_ilc": P["cf_ilc_table2"]}
        for k in CTRL_ORDER:
            o = c[k]
            peak = o.get("peak_accel_over_bound", o.get("peak_force_over_bound"))
            pr = paper_row.get(k)
            L.append(f"| {o['label']} | {o['dte_ac_rms_um']:.2f} | {o['mesh_force_ac_rms_kN']:.3f} | "
                     f"{o['contact_loss_pct']:.2f} | {o['reengagements']} | {o['dte_suppression_pct']:.2f} | "
                     f"{o['force_suppression_pct']:.2f} | {'-' if peak is None else f'{peak:.3f}'} | "
                     f"{'-' if pr is None else f'{pr[0]} / {pr[1]} / {pr[2]} / {pr[3]}'} |")
        L += ["", "![Figure 9](fig09_compare.png)", ""]
    if nr:
        term = nr["terminal"]
        pn = P["norollback_terminal"]
        L += ["| no-rollback terminal state | paper | ours | difference |", "|---|---|---|---|",
              f"| DTE AC RMS (µm) | {pn[0]:.3f} | {term['dte_ac_rms_um']:.3f} | {fmt_diff(term['dte_ac_rms_um'] - pn[0], 3)} |",
              f"| Mesh-force AC RMS (kN) | {pn[1]:.3f} | {term['mesh_force_ac_rms_kN']:.3f} | {fmt_diff(term['mesh_force_ac_rms_kN'] - pn[1], 3)} |",
              f"| Contact-loss rate (%) | {pn[2]:.3f} | {term['contact_loss_pct']:.3f} | {fmt_diff(term['contact_loss_pct'] - pn[2], 3)} |",
              f"| Re-engagements | {pn[3]} | {term['reengagements']} | {term['reengagements'] - pn[3]:+d} |",
              f"| Unsafe candidates executed / retained | - | {nr['audit']['unsafe_executed']} / {nr['audit']['unsafe_retained']} | |", ""]
    per = found.get("perturb")
    if per:
        s = per["statistics"]
        pp = P["perturb"]
        d, f = s["dte_suppression_pct"], s["force_suppression_pct"]
        rows = [("DTE suppression mean (%)", pp["dte_mean"], d["mean"], 2),
                ("DTE suppression median (%)", pp["dte_median"], d["median"], 2),
                ("DTE suppression Q1 (%)", pp["dte_q1"], d["q1"], 2), ("DTE suppression Q3 (%)", pp["dte_q3"], d["q3"], 2),
                ("Mesh-force suppression mean (%)", pp["force_mean"], f["mean"], 2),
                ("Mesh-force suppression median (%)", pp["force_median"], f["median"], 2),
                ("Mesh-force suppression Q1 (%)", pp["force_q1"], f["q1"], 2),
                ("Mesh-force suppression Q3 (%)", pp["force_q3"], f["q3"], 2),
                ("Cases with both positive", pp["both_positive"], s["both_positive"], 0),
                ("Cases with DTE >= 0", pp["dte_nonnegative"], s["dte_nonnegative"], 0),
                ("Cases with force >= 0", pp["force_nonnegative"], s["force_nonnegative"], 0),
                ("Median contact loss, selected (%)", pp["loss_median"], s["selected_contact_loss_pct_median"], 2),
                ("Median re-engagements, selected", pp["reeng_median"], s["selected_reengagements_median"], 1),
                ("Unsafe candidates executed (rollback)", pp["unsafe_executed"], s["audit"]["unsafe_executed"], 0),
                ("Unsafe candidates retained (rollback)", pp["unsafe_retained"], s["audit"]["unsafe_retained"], 0),
                ("Unsafe candidates executed (no rollback)", pp["norollback_unsafe_executed"],
                 s["audit"]["norollback_unsafe_executed"], 0),
                ("Cases fallen back to the baseline", pp["fallback"], s["fallback_to_baseline"], 0)]
        shard = per.get("shard") or ""
        whole = per.get("cases_requested", s["cases"])
        L += [f"## Section 3.6: {s['cases']} paired perturbation cases ({s['failed']} failed)", ""]
        if shard:
            L += [f"**This folder is shard {shard} of a {whole}-case batch**: its statistics cover its own cases only. "
                  "Merge the shards (`gearsim merge`) before comparing with the paper.", ""]
        counts = s["cases"] == 100 and not shard
        if not counts:
            L += [f"The paper's counts are over 100 cases; with {s['cases']} cases here the count rows show ours "
                  "scaled to 100 cases beside the paper's (the distribution rows need no scaling).", ""]
        L += ["| statistic | paper | ours | difference |", "|---|---|---|---|"]
        for name, p, o, nd in rows:
            is_count = nd == 0 and "retained" not in name
            if is_count and not counts and s["cases"] > 0:
                scaled = o * 100.0 / s["cases"]
                L.append(f"| {name} (per 100 cases) | {fmt(p, nd)} | {fmt(scaled, 1)} ({o} of {s['cases']}) | "
                         f"{fmt_diff(scaled - p, 1)} |")
            else:
                L.append(f"| {name} | {fmt(p, nd)} | {fmt(o, nd)} | {fmt_diff(o - p, nd)} |")
        L += ["", "![Figure 10](fig10_distributions.png)", "", "![Figure 11](fig11_paired.png)", "",
              "![Figure 12](fig12_selected_trials.png)", ""]
    if found.get("sensitivity"):
        L += ["## Sensitivity of the suppression to the factor groups", "",
              "Rank correlations over the completed cases of `cases.csv` (Spearman, and partial rank correlation "
              "with the other groups' ranks regressed out; positive: a larger factor, a larger suppression).", "",
              "| factor group | DTE: Spearman | DTE: partial | force: Spearman | force: partial |", "|---|---|---|---|---|"]
        tab = {(f, t): (sp, pr) for f, t, sp, pr in found["sensitivity"]}
        def corr(v):
            return f"{v:+.3f}" if np.isfinite(v) else "n/a"
        for f in sorted({k[0] for k in tab}):
            d, fo = tab[(f, "dte_suppression_pct")], tab[(f, "force_suppression_pct")]
            L.append(f"| {f} | {corr(d[0])} | {corr(d[1])} | {corr(fo[0])} | {corr(fo[1])} |")
        if any(not np.isfinite(t[3]) for t in found["sensitivity"]):
            L += ["", "n/a: a partial rank correlation needs more cases than factor groups + 2; a Spearman "
                      "correlation needs a factor and a suppression that vary."]
        L += ["", "![Figure 17](fig17_sensitivity.png)", ""]
    extra = [("fig18_calibration.png", "Calibration (Figure 18)"), ("fig13_order_spectrum.png", "Order spectra (Figure 13)"), ("fig14_campbell.png", "Campbell map (Figure 14)"),
             ("fig15_frequency_response.png", "Frequency response (Figure 15)"),
             ("fig16_sweep_map.png", "Sweep map (Figure 16)")]
    present = [(f, t) for f, t in extra if os.path.exists(os.path.join(out, f))]
    if present:
        L += ["## Spectra and sweeps", ""]
        for f, t in present:
            L += [f"![{t}]({f})", ""]
    path = os.path.join(out, "report.md")
    with open(path, "w") as fh:
        fh.write("\n".join(L) + "\n")
    written.append(path)


# ---------------------------------------------------------------- spectra: Figures 13-14

def fig13_orders(run, d, out, written):
    """The order spectrum of DTE and mesh force over the mid window, baseline beside the trade-off."""
    path = os.path.join(d, "trace.h5")
    if h5py is None or not os.path.exists(path):
        return
    with h5py.File(path, "r") as f:
        if "baseline/order_spectrum" not in f:
            return
        groups = [("baseline", "baseline (no control)", "0.35")]
        if "tradeoff/order_spectrum" in f and "tradeoff" in f:
            groups.append(("tradeoff", f"CF-ILC trade-off (trial {run['selected']['tradeoff']['trial']})", "tab:blue"))
        spec = {g: (np.asarray(f[g]["order_spectrum/order"]), np.asarray(f[g]["order_spectrum/dte"]),
                    np.asarray(f[g]["order_spectrum/mesh_force"])) for g, _, _ in groups}
    z = run.get("setup", {}).get("teeth_pinion") or 25
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, idx, unit in ((axes[0], 1, "DTE amplitude [µm]"), (axes[1], 2, "mesh-force amplitude [kN]")):
        for i, (g, label, col) in enumerate(groups):
            o, *vals = spec[g]
            if i == 0:
                ax.fill_between(o, vals[idx - 1], step="mid", color=col, alpha=0.35, lw=0)
            ax.plot(o, vals[idx - 1], drawstyle="steps-mid", color=col, lw=1.2, label=label)
        for k in range(1, 5):
            ax.axvline(k * z, color="tab:red", ls=":", lw=0.8, label="mesh orders k Z_p" if k == 1 else None)
        ax.set_ylabel(unit)
        ax.legend(loc="upper right")
    revs = 1.0 / max(1e-9, spec["baseline"][0][1])
    axes[0].set_title(f"(a) DTE (Z_p = {z}; {revs:.0f} whole revolutions, resolution 1/{revs:.0f} order)", fontsize=10)
    axes[1].set_title("(b) mesh force", fontsize=10)
    axes[1].set_xlabel("order of the pinion rotation [-]")
    fig.suptitle("Order spectra over the mid window (resampled on the mean phase)")
    save(fig, out, "fig13_order_spectrum", written)


def stft(t, y, seg):
    """Magnitude STFT with a Hann window of seg samples, half overlap: times, frequencies, |Y|."""
    fs = 1.0 / (t[1] - t[0])
    hop = seg // 2
    w = np.hanning(seg)
    starts = np.arange(0, len(y) - seg, hop)
    frames = np.stack([(y[s:s + seg] - y[s:s + seg].mean()) * w for s in starts])
    Y = np.abs(np.fft.rfft(frames, axis=1)) * 2.0 / w.sum()
    return t[starts + seg // 2], np.fft.rfftfreq(seg, 1.0 / fs), Y.T


def fig14_campbell(run, tr, out, written):
    """Time-frequency maps of the mesh force over the whole run, the mesh-order lines drawn over them."""
    if "tradeoff" not in tr.groups:
        return
    z = run.get("setup", {}).get("teeth_pinion") or 25
    panels = [("baseline", "(a) baseline (no control)"),
              ("tradeoff", f"(b) CF-ILC trade-off (trial {run['selected']['tradeoff']['trial']})")]
    maps = {g: stft(tr.groups[g]["t"], tr.groups[g]["F_mesh"] * 1e-3, 1024) for g, _ in panels}
    vmax = max(m[2].max() for m in maps.values())
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, (g, title) in zip(axes, panels):
        tt, ff, Y = maps[g]
        im = ax.pcolormesh(tt, ff, 20 * np.log10(np.maximum(Y, vmax * 1e-4) / vmax), shading="auto", cmap="magma",
                           vmin=-60, vmax=0)
        t = tr.groups[g]["t"]
        w = tr.groups[g]["omega_avg"]
        for k in range(1, 4):
            ax.plot(t, k * z * w / (2 * np.pi), color="c", lw=0.8, ls="--", label="mesh orders k Z_p" if k == 1 else None)
        ax.set_ylim(0, 2000)
        ax.grid(False)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("time t [s]")
    axes[0].set_ylabel("frequency [Hz]")
    axes[0].legend(loc="upper right")
    fig.colorbar(im, ax=axes, label="mesh-force amplitude [dB re the largest]")
    fig.suptitle("Campbell map of the mesh force (STFT, 102 ms Hann window)")
    fig.savefig(os.path.join(out, "fig14_campbell.png"))
    fig.savefig(os.path.join(out, "fig14_campbell.pdf"))
    written += [os.path.join(out, "fig14_campbell.png"), os.path.join(out, "fig14_campbell.pdf")]
    plt.close(fig)


# ---------------------------------------------------------------- sweeps: Figures 15-16

def read_sweep(d):
    with open(os.path.join(d, "sweep.csv")) as f:
        return [r for r in csv.DictReader(f) if not r["failure"]]


def axis_label(key):
    unit = key.rsplit("_", 2)
    for suffix, u in (("_rpm", "rpm"), ("_N_s_per_m", "N s/m"), ("_um", "µm"), ("_N", "N"), ("_Hz", "Hz"),
                      ("_s", "s"), ("_N_per_m", "N/m"), ("_mm", "mm"), ("_deg", "deg"), ("_kN", "kN")):
        if key.endswith(suffix):
            return f"{key[:-len(suffix)]} [{u}]"
    return key


def fig15_frequency_response(sw, rows, out, written):
    """DTE at the first mesh order against the swept key; with continuation, the up and down branches."""
    key = sw["sweep"]["axes"][0]["key"]
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    styles = {"up": ("tab:blue", "-", "^", "upward sweep"), "down": ("tab:red", "--", "v", "downward sweep"),
              "none": ("k", "-", "o", "points")}
    branches = sorted({r.get("branch", "none") for r in rows})
    for b in branches:
        pts = sorted([r for r in rows if r.get("branch", "none") == b], key=lambda r: float(r[key]))
        x = np.array([float(r[key]) for r in pts])
        col, ls, mk, label = styles.get(b, styles["none"])
        axes[0].plot(x, [float(r["dte_order_1_um"]) for r in pts], color=col, ls=ls, marker=mk, ms=3, lw=1, label=label)
        axes[1].plot(x, [float(r["contact_loss_pct"]) for r in pts], color=col, ls=ls, marker=mk, ms=3, lw=1, label=label)
    axes[0].set_ylabel("DTE at mesh order 1 [µm]")
    axes[1].set_ylabel("contact-loss rate [%]")
    axes[1].set_xlabel(axis_label(key))
    axes[0].legend(loc="center right")
    if key == "task.speed_rpm":
        z = sw.get("setup", {}).get("teeth_pinion") or 25
        top = axes[0].secondary_xaxis("top", functions=(lambda r: r * z / 60.0, lambda f: f * 60.0 / z))
        top.set_xlabel("mesh frequency [Hz]")
        fn = sw.get("derived", {}).get("natural_frequency_Hz")
        if fn:
            for ax in axes:
                ax.axvline(fn * 60.0 / z, color="0.5", ls=":", lw=1)
            axes[1].text(fn * 60.0 / z, axes[1].get_ylim()[1] * 0.5, f" natural frequency\n f_n = {fn:.1f} Hz",
                         va="center", fontsize=8, color="0.3")
    fig.suptitle("Frequency response of the mesh (" +
                 ("up and down branches: " if len(branches) > 1 else "") + "sweep of " + key + ")")
    save(fig, out, "fig15_frequency_response", written)


def fig16_heatmap(sw, rows, out, written):
    """A metric over a two-key grid."""
    kx, ky = sw["sweep"]["axes"][1]["key"], sw["sweep"]["axes"][0]["key"]
    xs = sorted({float(r[kx]) for r in rows})
    ys = sorted({float(r[ky]) for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, (m, label) in zip(axes, (("dte_ac_rms_um", "DTE AC RMS [µm]"), ("contact_loss_pct", "contact-loss rate [%]"))):
        Z = np.full((len(ys), len(xs)), np.nan)
        for r in rows:
            Z[ys.index(float(r[ky])), xs.index(float(r[kx]))] = float(r[m])
        im = ax.pcolormesh(xs, ys, Z, shading="nearest", cmap="viridis")
        ax.grid(False)
        fig.colorbar(im, ax=ax, label=label)
        ax.set_xlabel(axis_label(kx))
        ax.set_ylabel(axis_label(ky))
        ax.set_title(label, fontsize=10)
    fig.suptitle("Sweep over two keys (blank: a failed point)")
    save(fig, out, "fig16_sweep_map", written)


# ---------------------------------------------------------------- sensitivity: Figure 17

def ranks(v):
    """Average ranks, ties sharing their mean rank."""
    v = np.asarray(v, dtype=float)
    order = np.argsort(v, kind="mergesort")
    r = np.empty(len(v))
    i = 0
    while i < len(v):
        j = i
        while j + 1 < len(v) and v[order[j + 1]] == v[order[i]]:
            j += 1
        r[order[i:j + 1]] = 0.5 * (i + j) + 1.0
        i = j + 1
    return r


def spearman(x, y):
    rx, ry = ranks(x) - np.mean(ranks(x)), ranks(y) - np.mean(ranks(y))
    den = np.sqrt((rx * rx).sum() * (ry * ry).sum())
    return float((rx * ry).sum() / den) if den > 0 else float("nan")


def prcc(X, y):
    """Partial rank correlation of each column of X with y, the other columns' ranks regressed out."""
    R = np.column_stack([ranks(c) for c in X.T])
    ry = ranks(y)
    out = []
    for j in range(R.shape[1]):
        others = np.column_stack([np.ones(len(ry))] + [R[:, k] for k in range(R.shape[1]) if k != j])
        ex = R[:, j] - others @ np.linalg.lstsq(others, R[:, j], rcond=None)[0]
        ey = ry - others @ np.linalg.lstsq(others, ry, rcond=None)[0]
        den = np.sqrt((ex * ex).sum() * (ey * ey).sum())
        out.append(float((ex * ey).sum() / den) if den > 0 else float("nan"))
    return out


def sensitivity(rows):
    """Spearman and partial rank correlations of every factor group with both suppressions."""
    factors = [k for k in rows[0] if k.startswith("f_")]
    X = np.array([[float(r[f]) for f in factors] for r in rows])
    table = []
    for target in ("dte_suppression_pct", "force_suppression_pct"):
        y = np.array([float(r[target]) for r in rows])
        p = prcc(X, y) if len(rows) > len(factors) + 2 else [float("nan")] * len(factors)
        for j, f in enumerate(factors):
            table.append((f[2:], target, spearman(X[:, j], y), p[j]))
    return table


def fig17_tornado(rows, table, out, written):
    factors = sorted({t[0] for t in table})
    # one row order for both panels (the shared axis has one set of labels): by the larger
    # |Spearman| of the two suppressions, the strongest on top
    strength = {f: max(abs(t[2]) if np.isfinite(t[2]) else 0.0 for t in table if t[0] == f) for f in factors}
    order = sorted(factors, key=lambda f: strength[f])
    y = np.arange(len(order))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, target, title in ((axes[0], "dte_suppression_pct", "(a) DTE suppression"),
                              (axes[1], "force_suppression_pct", "(b) mesh-force suppression")):
        vals = {t[0]: (t[2], t[3]) for t in table if t[1] == target}
        ax.barh(y - 0.2, [vals[f][0] for f in order], height=0.4, color="tab:blue", label="Spearman rank correlation")
        ax.barh(y + 0.2, [vals[f][1] for f in order], height=0.4, color="tab:orange", label="partial rank correlation")
        ax.set_yticks(y, order)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_xlim(-1, 1)
        ax.set_xlabel("correlation with the suppression [-]")
        ax.set_title(title, fontsize=10)
    axes[1].legend(loc="lower right")
    fig.suptitle(f"Sensitivity of the suppression to each factor group ({len(rows)} cases)")
    save(fig, out, "fig17_sensitivity", written)


# ---------------------------------------------------------------- calibrate: Figure 18

def fig18_convergence(cal_summary, d, out, written):
    """The best cost against the evaluations, by stage, and the best point's parameters."""
    c = cal_summary["calibration"]
    hist = np.array(c["best_cost_history"], dtype=float)
    if len(hist) == 0:
        return
    keys = list(c["parameters"])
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
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    ax = axes[0]
    ax.semilogy(np.arange(1, len(hist) + 1), np.maximum(hist, 1e-16), color="k", lw=1.2, label="best cost so far")
    g = c["stages"]["global"]["evaluations"]
    l = c["stages"]["local"]["evaluations"]
    ax.axvspan(1.5, 1.5 + g, color="tab:orange", alpha=0.12, label=f"global stage (CRS2, {g} evaluations)")
    ax.axvspan(1.5 + g, 1.5 + g + l, color="tab:blue", alpha=0.12, label=f"local stage (BOBYQA, {l} evaluations)")
    ax.set_xlabel("evaluation [-]")
    ax.set_ylabel("cost: sum of squared weighted residuals [-]")
    ax.set_title(f"(a) convergence: {c['cost_initial']:.3g} at the start, {c['cost']:.3g} fitted", fontsize=10)
    ax.legend(loc="upper right")
    ax = axes[1]
    if evals:
        best, track = None, []
        for e in evals:
            if best is None or e["cost"] < best["cost"]:
                best = e
            track.append(best["x"])
        track = np.array(track)
        for j, k in enumerate(keys):
            p = c["parameters"][k]
            lo, hi = p["min"], p["max"]
            if p["scale"] == "log":
                u = (np.log(track[:, j]) - np.log(lo)) / (np.log(hi) - np.log(lo))
            else:
                u = (track[:, j] - lo) / (hi - lo)
            ax.plot(np.arange(1, len(u) + 1), u, lw=1.2, label=k)
        ax.set_ylim(-0.05, 1.05)
        ax.set_xlabel("computed evaluation (journal order) [-]")
        ax.set_ylabel("position within [min, max] [-]")
        ax.legend(loc="best", fontsize=8)
    ax.set_title("(b) the best point's parameters", fontsize=10)
    fig.suptitle("Gearsim calibrate")
    save(fig, out, "fig18_calibration", written)


# ---------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", help="gearsim output folders (run, ablate, compare, perturb, sweep)")
    ap.add_argument("--out", default=os.path.join("out", "figures"), help="folder for the figures and the report (default out/figures)")
    ap.add_argument("--report", action="store_true", help="also write report.md")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    found = {"dirs": {}}
    for d in a.dirs:
        if not os.path.exists(os.path.join(d, "summary.json")):
            print(f"plot.py: {d}: no summary.json, not a gearsim output folder", file=sys.stderr)
            return 2
        s = load_summary(d)
        k = kind_of(s)
        found[k] = s
        found["dirs"][k] = d
    written = []
    if "run" in found:
        tr = Traces(found["dirs"]["run"])
        fig2_task(found["run"], tr, a.out, written)
        fig3_improvement(found["run"], a.out, written)
        fig4_cost(found["run"], tr, a.out, written)
        fig5_overlay(found["run"], tr, a.out, written)
        fig6_input(found["run"], tr, a.out, written)
        fig13_orders(found["run"], found["dirs"]["run"], a.out, written)
        fig14_campbell(found["run"], tr, a.out, written)
    if "ablate" in found:
        fig7_ablation(found["ablate"], a.out, written, found.get("compare"))
        fig8_map(found["ablate"], a.out, written, found.get("compare"))
    if "compare" in found:
        fig9_compare(found["compare"], a.out, written)
    if "perturb" in found:
        rows = read_cases(found["dirs"]["perturb"])
        fig10_distributions(found["perturb"], rows, a.out, written)
        fig11_paired(found["perturb"], rows, a.out, written)
        fig12_histogram(found["perturb"], a.out, written)
        if len(rows) >= 3:
            found["sensitivity"] = sensitivity(rows)
            fig17_tornado(rows, found["sensitivity"], a.out, written)
    if "calibrate" in found:
        fig18_convergence(found["calibrate"], found["dirs"]["calibrate"], a.out, written)
    if "sweep" in found:
        srows = read_sweep(found["dirs"]["sweep"])
        axes = found["sweep"]["sweep"]["axes"]
        if srows and len(axes) == 1:
            fig15_frequency_response(found["sweep"], srows, a.out, written)
        elif srows and len(axes) == 2:
            fig16_heatmap(found["sweep"], srows, a.out, written)
    if a.report:
        report(found, a.out, written)
    for w in written:
        print(w)
    return 0


if __name__ == "__main__":
    sys.exit(main())
