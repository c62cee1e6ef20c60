"""gearsim sweep: the frequency response of a one-key sweep (Figure 15) and the map of a two-key
sweep (Figure 16)."""

import os

import numpy as np

from .common import COLUMN_IN, key_label, legend_below, new_figure, pyplot, read_csv_rows

BRANCH = {"up": ("tab:blue", "-", "^", "upward sweep"), "down": ("tab:red", "--", "v", "downward sweep"),
          "none": ("k", "-", "o", "points")}


def fig15_frequency_response(sw, rows, out, name):
    plt = pyplot()
    key = sw["sweep"]["axes"][0]["key"]
    fig, axes = new_figure(COLUMN_IN, 4.0, 2, 1, sharex=True)
    branches = sorted({r.get("branch") or "none" for r in rows})
    for b in branches:
        pts = sorted([r for r in rows if (r.get("branch") or "none") == b], key=lambda r: float(r[key]))
        x = np.array([float(r[key]) for r in pts])
        col, ls, mk, label = BRANCH.get(b, BRANCH["none"])
        for ax, m in zip(axes, ("dte_order_1_um", "contact_loss_pct")):
            ax.plot(x, [float(r[m]) for r in pts], color=col, ls=ls, marker=mk, ms=2.5, lw=0.9, label=label)
    axes[0].set_ylabel("DTE, mesh order 1 [µm]")
    axes[1].set_ylabel("contact-loss rate [%]")
    axes[1].set_xlabel(key_label(key))
    axes[0].set_title("(a) DTE amplitude at the mesh frequency", loc="left")
    axes[1].set_title("(b) contact loss", loc="left")
    handles = axes[0].get_legend_handles_labels()[0]
    fn_note = ""
    if key == "task.speed_rpm":
        z = sw.get("setup", {}).get("teeth_pinion") or 25
        top = axes[0].secondary_xaxis("top", functions=(lambda r: r * z / 60.0, lambda f: f * 60.0 / z))
        top.set_xlabel("mesh frequency [Hz]")
        fn = sw.get("derived", {}).get("natural_frequency_Hz")
        if fn:
            for ax in axes:
                ax.axvline(fn * 60.0 / z, color="0.4", ls=":", lw=1.0, zorder=0)
            handles.append(plt.Line2D([], [], color="0.4", ls=":", lw=1.0,
                                      label=f"natural frequency f_n = {fn:.1f} Hz"))
            fn_note = f" Dotted: the speed whose mesh frequency is the linear natural frequency f_n = {fn:.1f} Hz."
    legend_below(fig, handles, ncol=2 if len(handles) > 2 else len(handles))
    out.save(fig, name,
             f"Frequency response of the mesh over a sweep of {key}: (a) the DTE amplitude at the first mesh order, "
             "(b) the contact-loss rate" + (", each point started from the state the previous point ended in, "
                                            "sweeping up and down" if len(branches) > 1 else "") + "." + fn_note)


def fig16_heatmap(sw, rows, out, name):
    from matplotlib.ticker import FixedLocator, FuncFormatter
    ky, kx = sw["sweep"]["axes"][0]["key"], sw["sweep"]["axes"][1]["key"]
    xs = sorted({float(r[kx]) for r in rows})
    ys = sorted({float(r[ky]) for r in rows})
    fig, axes = new_figure(COLUMN_IN, 4.9, 2, 1)
    ranges = []
    for ax, (m, label, title, unit, nd) in zip(axes, (("dte_ac_rms_um", "DTE AC RMS [µm]", "(a) DTE AC RMS", "µm", 2),
                                                      ("contact_loss_pct", "contact-loss rate [%]",
                                                       "(b) contact-loss rate", "%", 2))):
        grid = np.full((len(ys), len(xs)), np.nan)
        for r in rows:
            grid[ys.index(float(r[ky])), xs.index(float(r[kx]))] = float(r[m])
        lo, hi = np.nanmin(grid), np.nanmax(grid)
        im = ax.pcolormesh(xs, ys, grid, shading="nearest", cmap="viridis", vmin=lo, vmax=hi)
        ax.grid(False)
        cb = fig.colorbar(im, ax=ax, label=label)
        if hi > lo:
            cb.locator = FixedLocator(np.linspace(lo, hi, 5))
            cb.formatter = FuncFormatter(lambda v, _, nd=nd: f"{v:.{nd}f}")
            cb.update_ticks()
        rel = 100.0 * (hi - lo) / abs(hi) if hi != 0 else 0.0
        span = f"{lo:.{nd}f}–{hi:.{nd}f} {unit}"
        small = rel < 10 and unit != "%"
        ranges.append(f"{title[4:]} {span}" + (f" (range {rel:.1f} % of the largest)" if small else ""))
        ax.set_title(f"{title}: {span}" + (f", range {rel:.1f} %" if small else ""))
        ax.set_xlabel(key_label(kx))
        ax.set_ylabel(key_label(ky))
    out.save(fig, name,
             f"Uncontrolled metrics over the grid of {kx} and {ky} (a blank cell: a failed point); each colour scale "
             "spans its map's own minimum to maximum, not zero: " + "; ".join(ranges) + ".")


def draw(folder, out, suffix=""):
    sw = folder.summary
    rows = read_csv_rows(os.path.join(folder.dir, "sweep.csv"))
    axes = sw["sweep"]["axes"]
    name = {1: "fig15_frequency_response", 2: "fig16_sweep_map"}.get(len(axes), "fig15/16")
    if not rows:
        out.skip(name + suffix, f"{folder.dir}: no completed point in sweep.csv")
    elif len(axes) == 1:
        fig15_frequency_response(sw, rows, out, name + suffix)
    elif len(axes) == 2:
        fig16_heatmap(sw, rows, out, name + suffix)
    else:
        out.skip("fig15_frequency_response, fig16_sweep_map",
                 f"{folder.dir} sweeps {len(axes)} keys; the figures show one key (15) or two (16)")
