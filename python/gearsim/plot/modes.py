"""gearsim modes: the interference diagram, each natural frequency against every mesh's
first orders over the task's speed range, their crossings marked."""

import numpy as np

from .common import COLUMN_IN, legend_below, new_figure

ORDERS = 3  # the mesh orders drawn, as the summaries fit


def fig_interference(modes, out):
    lo, hi = modes["task_speed_rpm"]
    hi = hi if hi > lo else lo + 1.0
    rpm = np.array([0.0, hi * 1.05])
    freqs = [m["frequency_Hz"] for m in modes["modes"] if m["frequency_Hz"] > 0]
    fmax = 1.1 * max(freqs + [ORDERS * max(m["mesh_Hz_per_task_rpm"] for m in modes["meshes"]) * hi])
    fig, ax = new_figure(COLUMN_IN, 3.2)
    for i, f in enumerate(freqs):
        ax.axhline(f, color="0.55", lw=0.7, ls=(0, (5, 3)))
        ax.annotate(f"{f:.0f} Hz", (rpm[-1], f), xytext=(-2, 2), textcoords="offset points", ha="right",
                    va="bottom", fontsize=6.5, color="0.35")
    colors = ["C0", "C3", "C2", "C1", "C4"]
    handles = []
    for j, m in enumerate(modes["meshes"]):
        c = colors[j % len(colors)]
        for k in range(1, ORDERS + 1):
            slope = k * m["mesh_Hz_per_task_rpm"]
            (h,) = ax.plot(rpm, slope * rpm, color=c, lw=1.0, ls=["-", "--", ":"][k - 1],
                           label=f"{m['name']} {k}× mesh order")
            handles.append(h)
            # a crossing inside the task's speed range is a resonance the task passes through
            for f in freqs:
                r = f / slope
                if lo <= r <= hi:
                    ax.plot([r], [f], "o", ms=3.2, mfc="w", mec=c, mew=0.9, zorder=3)
    ax.axvspan(lo, hi, color="0.93", zorder=0)
    ax.set_xlim(rpm[0], rpm[-1])
    ax.set_ylim(0, fmax)
    ax.set_xlabel("task speed (drive body) [rpm]")
    ax.set_ylabel("frequency [Hz]")
    legend_below(fig, handles, ncol=2)
    out.save(fig, "interference",
             "Interference diagram: the natural frequencies of the linearised drivetrain (dashed, every mesh at its "
             "mean stiffness, contact closed) against the first three orders of every mesh's frequency over the "
             "task's speed (shaded: the range the task covers); circles: the crossings inside it, the speeds at "
             "which the task passes a resonance.")


def draw(folder, out):
    fig_interference(folder.summary, out)
