"""gearsim compare: suppression against each controller's own cost (Figure 9)."""

import numpy as np

from .common import COLUMN_IN, CTRL_COLOR, CTRL_LABEL, CTRL_ORDER, legend_below, new_figure, pyplot


def bar_values(ax, y, v, nd, lim):
    """Each bar's value at its end (inside a long bar, past a short one)."""
    for yi, vi in zip(y, v):
        if not np.isfinite(vi):
            ax.text(0.01 * lim, yi, "n/a", ha="left", va="center", color="0.3")
        elif vi > 0.72 * lim:
            ax.text(vi - 0.01 * lim, yi, f"{vi:.{nd}f}", ha="right", va="center", color="w")
        else:
            ax.text(vi + 0.01 * lim, yi, f"{vi:.{nd}f}", ha="left", va="center", color="k")


def peak_over_bound(ctrl):
    for k in ("peak_accel_over_bound", "peak_force_over_bound"):
        if ctrl.get(k) is not None:
            return float(ctrl[k])
    return np.nan


def fig9_compare(cmp, out):
    from matplotlib.patches import Patch
    plt = pyplot()
    c = cmp["controllers"]
    keys = [k for k in CTRL_ORDER if k in c]
    names = [CTRL_LABEL[k] for k in keys]
    cols = [CTRL_COLOR[k] for k in keys]
    y = np.arange(len(keys))
    fig, axes = new_figure(COLUMN_IN, 5.0, 3, 1, sharey=True)
    # (a) the two suppressions, side by side per controller
    ax = axes[0]
    d = np.array([c[k]["dte_suppression_pct"] for k in keys])
    f = np.array([c[k]["force_suppression_pct"] for k in keys])
    lim = 1.2 * max(d.max(), f.max(), 1.0)
    ax.barh(y - 0.2, d, 0.38, color=cols)
    ax.barh(y + 0.2, f, 0.38, color=cols, alpha=0.55, hatch="////", edgecolor="w", lw=0)
    bar_values(ax, y - 0.2, d, 1, lim)
    bar_values(ax, y + 0.2, f, 1, lim)
    ax.set_xlim(0, lim)
    ax.set_xlabel("AC RMS suppression [%]")
    ax.set_title("(a) suppression: DTE (solid), mesh force (hatched)")
    # (b) peak actuation against its bound: the PIDs' acceleration, CF-ILC's force
    ax = axes[1]
    peak = np.array([peak_over_bound(c[k]) for k in keys])
    ax.barh(y, np.nan_to_num(peak), 0.5, color=cols)
    ax.axvline(1.0, color="tab:red", ls="--", lw=1.0, zorder=3)
    bar_values(ax, y, peak, 2, 1.3)
    ax.set_xlim(0, 1.3)
    ax.set_xlabel("peak actuation / its bound [-]")
    ax.set_title(f"(b) PIDs: |a| / {cmp['accel_bound_rad_per_s2']:g} rad/s²; CF-ILC: |u| / {cmp['force_bound_kN']:g} kN")
    # (c) the speed channel's cost: how far the mean speed left the task
    ax = axes[2]
    dw = np.array([c[k]["max_speed_deviation_rad_per_s"] for k in keys])
    lim = 1.25 * max(dw.max(), 1e-3)
    ax.barh(y, dw, 0.5, color=cols)
    bar_values(ax, y, dw, 2, lim)
    ax.set_xlim(0, lim)
    ax.set_xlabel("max |ω_avg − task| [rad/s]")
    ax.set_title("(c) mean speed moved off the task")
    axes[0].set_yticks(y, names)
    axes[0].invert_yaxis()
    for ax in axes:
        ax.grid(axis="y", visible=False)
    legend_below(fig, [Patch(color="0.4", label="DTE"), Patch(facecolor="0.4", alpha=0.55, hatch="////",
                                                              edgecolor="w", label="mesh force"),
                       plt.Line2D([], [], color="tab:red", ls="--", label="the bound")], ncol=3)
    out.save(fig, "fig09_compare",
             "The controllers on the nominal condition: (a) their DTE and mesh-force AC RMS suppression over the "
             "mid window, (b) their peak actuation over its bound (the PIDs' commanded acceleration, CF-ILC's "
             "force; no control has none), (c) the largest deviation of the mean speed from the prescribed task, "
             "in rad/s as the CLI reports it.")


def draw(folder, out):
    fig9_compare(folder.summary, out)
