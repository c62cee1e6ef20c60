"""gearsim perturb: the suppression distributions (Figure 10), the paired comparison (11), the
selected trials (12) and the rank correlations of the factor groups (17)."""

import os

import numpy as np

from .common import (COLUMN_IN, CTRL_COLOR, PAPER_EDGE, PAPER_FILL, legend_below, new_figure, pyplot,
                     read_csv_rows)

CFILC = CTRL_COLOR["cf_ilc"]
FACTOR_NAME = {"stiffness": "mesh stiffness", "speed": "speed levels", "resistance": "speed resistance",
               "backlash": "backlash", "damping": "contact damping", "load": "static load",
               "te": "TE amplitude", "inertia_pinion": "pinion inertia", "inertia_gear": "gear inertia",
               "gain": "learning gain", "retention": "retention", "cutoff": "low-pass cutoff",
               "bounds": "input bounds"}
BOOTSTRAP = 1000  # resamples of the cases, numpy default_rng(0)


def read_cases(d):
    return read_csv_rows(os.path.join(d, "cases.csv"))


def factor_name(f):
    return FACTOR_NAME.get(f, f.replace("_", " "))


# ---------------------------------------------------------------- rank statistics

def ranks(v):
    """Average ranks, ties sharing their mean rank."""
    _, inv, cnt = np.unique(np.asarray(v, dtype=float), return_inverse=True, return_counts=True)
    end = np.cumsum(cnt)
    return (end - 0.5 * (cnt - 1))[inv]


def spearman(x, y):
    rx, ry = ranks(x), ranks(y)
    rx, ry = rx - rx.mean(), ry - ry.mean()
    den = np.sqrt((rx * rx).sum() * (ry * ry).sum())
    return float((rx * ry).sum() / den) if den > 0 else float("nan")


def prcc(X, y):
    """Partial rank correlation of each column of X with y, the other columns' ranks held fixed:
    from the inverse of the rank correlation matrix."""
    X = np.asarray(X, dtype=float)
    R = np.column_stack([ranks(c) for c in X.T] + [ranks(y)])
    out = np.full(X.shape[1], np.nan)
    live = np.flatnonzero(R.std(axis=0)[:-1] > 0)
    if R[:, -1].std() == 0 or len(y) <= len(live) + 2:
        return list(out)
    C = np.corrcoef(R[:, list(live) + [R.shape[1] - 1]], rowvar=False)
    P = np.linalg.pinv(C)
    out[live] = -P[:-1, -1] / np.sqrt(P[:-1, :-1].diagonal() * P[-1, -1])
    return list(out)


TARGETS = ("dte_suppression_pct", "force_suppression_pct")


def sensitivity(rows):
    """Spearman and partial rank correlations of every factor group with both suppressions, with
    their bootstrap 95 % intervals: rows of (factor, target, spearman, prcc, spearman_ci, prcc_ci)."""
    factors = [k for k in rows[0] if k.startswith("f_")]
    X = np.array([[float(r[f]) for f in factors] for r in rows])
    rng = np.random.default_rng(0)
    draws = [rng.integers(0, len(rows), len(rows)) for _ in range(BOOTSTRAP)]
    table = []
    for target in TARGETS:
        y = np.array([float(r[target]) for r in rows])
        p = prcc(X, y)
        sp = [spearman(X[:, j], y) for j in range(len(factors))]
        bs = np.array([[spearman(X[i, j], y[i]) for j in range(len(factors))] for i in draws])
        bp = np.array([prcc(X[i], y[i]) for i in draws])
        for j, f in enumerate(factors):
            table.append((f[2:], target, sp[j], p[j], interval(bs[:, j]), interval(bp[:, j])))
    return table


def interval(samples):
    """The 2.5-97.5 % percentiles of the finite resamples (none if fewer than half are finite)."""
    s = samples[np.isfinite(samples)]
    if len(s) < 0.5 * len(samples):
        return (float("nan"), float("nan"))
    return (float(np.percentile(s, 2.5)), float(np.percentile(s, 97.5)))


def sensitivity_order(table):
    """The factor groups, strongest first: by the larger |Spearman| of the two suppressions."""
    factors = sorted({t[0] for t in table})
    strength = {f: max(abs(t[2]) if np.isfinite(t[2]) else 0.0 for t in table if t[0] == f) for f in factors}
    return sorted(factors, key=lambda f: (-strength[f], f))


# ---------------------------------------------------------------- Figure 10: distributions

def far_tail(v):
    """The few cases far above the rest (fewer than a tenth of them, past a gap of more than a
    third of the whole range above the median), which would squeeze the bulk into a corner."""
    s = np.unique(v)
    med = float(np.median(v))
    span = s[-1] - s[0] if len(s) > 1 else 0.0
    for lo, hi in zip(s[:-1], s[1:]):
        if lo >= med and hi - lo > span / 3 and np.count_nonzero(v >= hi) < 0.1 * len(v):
            return v >= hi
    return np.zeros(len(v), dtype=bool)


def fig10_distributions(per, rows, out, paper):
    from matplotlib.ticker import MaxNLocator
    plt = pyplot()
    p = paper["perturb"] if paper else {}
    cols = [("dte_suppression_pct", "(a) DTE", "DTE suppression [%]", None, "dte_median"),
            ("force_suppression_pct", "(b) mesh force", "mesh-force suppression [%]", None, "force_median"),
            ("selected_loss_pct", "(c) contact loss", "contact-loss rate [%]", 0.05, "loss_median"),
            ("selected_reeng", "(d) re-engagements", "re-engagements [-]", 1.0, "reeng_median")]
    fig, axes = new_figure(5.0, 4.6, 2, 2)
    logged, clipped = [], []
    for ax, (k, title, xlabel, step, pk) in zip(axes.flat, cols):
        v_all = np.array([float(r[k]) for r in rows])
        far = far_tail(v_all)
        v = v_all[~far]
        if step:
            # a discrete quantity (a count, or a count over the window's samples): one bar per value
            # step, wider steps when the values spread far
            width = step * max(1, int(np.ceil((v.max() - v.min()) / step / 40)))
            bins = np.arange(v.min() - width / 2, v.max() + width, width)
        else:
            bins = 20
        n, _, _ = ax.hist(v, bins=bins, color=CFILC, alpha=0.85, edgecolor="w", lw=0.3)
        top = np.sort(n)[::-1]
        if len(top) > 1 and top[1] > 0 and top[0] > 5 * top[1]:
            ax.set_yscale("log")
            ax.set_ylim(0.7, top[0] * 2.5)
            logged.append(title[:3])
        else:
            ax.yaxis.set_major_locator(MaxNLocator(integer=True, steps=[1, 2, 5, 10]))
        if far.any():
            # the far cases are counted in a note at the right edge, not drawn as lone bars
            unit = " %" if k.endswith("_pct") else ""
            lo, hi = v_all[far].min(), v_all[far].max()
            span = f"{lo:.3g}{unit}" if lo == hi else f"{lo:.3g}\u2013{hi:.3g}{unit}"
            ax.text(0.97, 0.95, f"+{int(far.sum())} beyond:\n{span}", transform=ax.transAxes, ha="right", va="top",
                    fontsize="small", color="0.3")
            clipped.append(f"{title[:3]} {int(far.sum())} cases at {span} are counted in the note")
        med = float(np.median(v_all))
        ax.axvline(med, color="k", ls="-", lw=1.0)
        txt = f"median {med:g}" if step == 1.0 else f"median {med:.2f}"
        if p.get(pk) is not None:
            ax.axvline(p[pk], color="tab:red", ls=(0, (2, 1.5)), lw=1.2)
            txt += f" (paper {p[pk]:g})"
        ax.set_title(f"{title}\n{txt}")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("cases")
    handles = [plt.Line2D([], [], color="k", lw=1.0, label="median, gearsim")]
    if paper:
        handles.append(plt.Line2D([], [], color="tab:red", ls=(0, (2, 1.5)), lw=1.2, label="median, paper"))
    legend_below(fig, handles, ncol=2)
    out.save(fig, "fig10_distributions",
             f"Distributions over the {len(rows)} completed paired perturbation cases: (a) the DTE and (b) the "
             "mesh-force AC RMS suppression of the selected trial, its (c) contact-loss rate and (d) re-engagements "
             "(one bar per possible value); solid black: gearsim's median (of every case), dashed red: the paper's" +
             (f"; {', '.join(logged)} on a log count axis, one bar holding most cases" if logged else "") +
             (f"; {'; '.join(clipped)}" if clipped else "") + ".")


# ---------------------------------------------------------------- Figure 11: paired

def fig11_paired(per, rows, out):
    fig, axes = new_figure(5.0, 2.9, 1, 2)
    for ax, (b, s, title) in zip(axes, (("baseline_dte_um", "selected_dte_um", "(a) DTE AC RMS [µm]"),
                                        ("baseline_force_kN", "selected_force_kN", "(b) mesh-force AC RMS [kN]"))):
        x = np.array([float(r[b]) for r in rows])
        y = np.array([float(r[s]) for r in rows])
        # the bulk fills the panel; the cases far out (past three interquartile ranges above the
        # upper quartile) stay in an inset of the whole range
        q1, q3 = np.percentile(x, [25, 75])
        far = x > q3 + 3.0 * (q3 - q1)
        lo, hi = min(x[~far].min(), y[~far].min()), max(x[~far].max(), y[~far].max())
        pad = 0.06 * (hi - lo)
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], color="k", lw=0.7)
        ax.plot(x[~far], y[~far], "o", ms=3, color=CFILC, alpha=0.7, mew=0)
        ax.set_xlim(lo - pad, hi + pad)
        ax.set_ylim(lo - pad, hi + pad)
        ax.set_xlabel("uncontrolled baseline")
        ax.set_ylabel("selected CF-ILC trial")
        ax.set_title(title + "\nbelow the line: improved")
        if far.any():
            ins = ax.inset_axes([0.05, 0.6, 0.36, 0.36])
            a, b_ = min(x.min(), y.min()), max(x.max(), y.max())
            ins.plot([a, b_], [a, b_], color="k", lw=0.6)
            ins.plot(x, y, "o", ms=2, color=CFILC, alpha=0.7, mew=0)
            ins.plot(x[far], y[far], "o", ms=3, mfc="none", mec="tab:red", mew=0.8)
            ins.set_xticks([])
            ins.set_yticks([])
    out.save(fig, "fig11_paired",
             "Each perturbation case's selected CF-ILC trial against its uncontrolled baseline on the same sampled "
             "plant, (a) DTE and (b) mesh-force AC RMS; below the diagonal CF-ILC improved. A case far out (past "
             "three interquartile ranges above the upper quartile of the baseline; red ring) is shown only in the "
             "inset (top left) of all the cases.")


# ---------------------------------------------------------------- Figure 12: selected trials

def fig12_histogram(per, out, paper):
    h = per["statistics"]["selected_trial_histogram"]
    n = per["statistics"]["completed"]
    ph = paper["histogram"] if paper else {}
    top = max(int(k) for k in list(h) + list(ph))
    fig, ax = new_figure(COLUMN_IN, 2.6)
    ks = np.arange(0, top + 1)
    ax.bar(ks - 0.2, [100.0 * h.get(str(k), 0) / max(1, n) for k in ks], 0.4, color=CFILC,
           label=f"gearsim ({n} cases)")
    if ph:
        ax.bar([int(k) + 0.2 for k in ph], [float(v) for v in ph.values()], 0.4, color=PAPER_FILL,
               edgecolor=PAPER_EDGE, lw=0.5, hatch="////", label="paper (100 cases; trials 4–7 reported)")
    # every trial ticked: the mode must carry its number
    ax.set_xticks(ks)
    ax.set_xlim(-0.6, top + 0.6)
    ax.grid(axis="x", visible=False)
    ax.set_xlabel("selected trade-off trial (0: fell back to the baseline)")
    ax.set_ylabel("share of the cases [%]")
    legend_below(ax.figure, ax.get_legend_handles_labels()[0], ncol=1)
    out.save(fig, "fig12_selected_trials",
             "Which learning trial the trade-off selection took in each perturbation case (0: none was better, it "
             "fell back to the baseline), as a share of the cases; the paper reports the counts of trials 4–7 only.")


# ---------------------------------------------------------------- Figure 17: sensitivity

def fig17_tornado(rows, table, out):
    plt = pyplot()
    order = sensitivity_order(table)
    y = np.arange(len(order))
    fig, axes = new_figure(5.0, 1.5 + 0.2 * len(order), 1, 2, sharey=True)
    for ax, target, title in ((axes[0], "dte_suppression_pct", "(a) DTE suppression"),
                              (axes[1], "force_suppression_pct", "(b) mesh-force suppression")):
        vals = {t[0]: t[2:] for t in table if t[1] == target}
        for dy, i, ci, col, label in ((-0.2, 0, 2, "tab:blue", "Spearman rank correlation"),
                                      (0.2, 1, 3, "tab:orange", "partial rank correlation")):
            v = np.array([vals[f][i] for f in order])
            lo = np.array([vals[f][ci][0] for f in order])
            hi = np.array([vals[f][ci][1] for f in order])
            ax.barh(y + dy, np.nan_to_num(v), 0.4, color=col, label=label, zorder=2)
            ok = np.isfinite(lo) & np.isfinite(v)
            ax.errorbar(v[ok], (y + dy)[ok], xerr=[v[ok] - lo[ok], hi[ok] - v[ok]], fmt="none", ecolor="k",
                        elinewidth=0.6, capsize=1.5, zorder=3)
        ax.axvline(0, color="k", lw=0.7, zorder=1)
        ax.set_xlim(-1, 1)
        ax.set_xlabel("rank correlation [-]")
        ax.set_title(title)
        ax.grid(axis="y", visible=False)
    axes[0].set_yticks(y, [factor_name(f) for f in order])
    axes[0].invert_yaxis()
    handles = axes[0].get_legend_handles_labels()[0]
    handles.append(plt.Line2D([], [], color="k", marker="|", lw=0.6, label="bootstrap 95 % interval"))
    legend_below(fig, handles, ncol=2)
    out.save(fig, "fig17_sensitivity",
             f"Rank correlation of each perturbed factor group with the suppression over {len(rows)} cases "
             "(Spearman, and partial rank correlation with the other groups' ranks held fixed; positive: a "
             "larger factor, a larger suppression), strongest first; the bars' 95 % intervals are percentile "
             f"bootstrap intervals over {BOOTSTRAP} resamples of the cases (numpy default_rng(0)). A missing bar: "
             "the correlation is undefined (a partial rank correlation needs more cases than groups + 2).")


def draw(folder, out, paper):
    rows = read_cases(folder.dir)
    if rows:
        fig10_distributions(folder.summary, rows, out, paper)
        fig11_paired(folder.summary, rows, out)
    else:
        out.skip("fig10_distributions, fig11_paired", f"{folder.dir}: no completed case in cases.csv")
    fig12_histogram(folder.summary, out, paper)
    if len(rows) >= 3:
        folder.sensitivity = sensitivity(rows)
        fig17_tornado(rows, folder.sensitivity, out)
    else:
        out.skip("fig17_sensitivity", f"{len(rows)} completed case(s): rank correlations need 3 or more")
