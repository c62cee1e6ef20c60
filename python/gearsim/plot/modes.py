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


def fig_planetary_modes(modes, out):
    """One mode of each kind (the lowest non-rigid one) drawn on the set's geometry: each member
    displaced by its mode translation, a spoke turned by its rotation (both scaled to show)."""
    planets = {p["body"]: p for p in modes["planets"]}
    picks = []
    for kind in ("rotational", "translational", "planet"):
        m = next((m for m in modes["modes"] if m.get("kind") == kind and m["frequency_Hz"] > 0), None)
        if m is not None:
            picks.append((kind, m))
    fig, axes = new_figure(6.8, 2.6, 1, len(picks), squeeze=False)
    # the size of each body as drawn (mm): planets by their pin radius, the rest around the centre
    r_c = max(p["radius_mm"] for p in planets.values())
    for ax, (kind, m) in zip(axes[0], picks):
        shape = m["shape"]
        big = max(max(abs(v.get("x_m", 0.0)), abs(v.get("y_m", 0.0))) for v in shape.values()) or 1.0
        scale = 0.25 * r_c / big  # the largest translation drawn as a quarter of the pin radius
        turn = max(abs(v.get("theta_rad", 0.0)) for v in shape.values()) or 1.0
        t = np.linspace(0, 2 * np.pi, 90)
        for body, v in shape.items():
            if body in planets:
                psi = np.radians(planets[body]["position_deg"])
                cx, cy, rad = r_c * np.cos(psi), r_c * np.sin(psi), 0.42 * r_c
            else:
                cx, cy = 0.0, 0.0
                rad = {"ring": 1.45 * r_c, "carrier": 1.0 * r_c}.get(body, 0.55 * r_c)
            ax.plot(cx + rad * np.cos(t), cy + rad * np.sin(t), color="0.8", lw=0.6)
            dx, dy = scale * v.get("x_m", 0.0), scale * v.get("y_m", 0.0)
            ang = 0.6 * v.get("theta_rad", 0.0) / turn  # the largest rotation drawn as 0.6 rad
            color = "C3" if body in planets else {"sun": "C0", "ring": "C2", "carrier": "C1"}.get(body, "k")
            ax.plot(cx + dx + rad * np.cos(t), cy + dy + rad * np.sin(t), color=color, lw=1.0)
            ax.plot([cx + dx, cx + dx + rad * np.cos(np.pi / 2 + ang)], [cy + dy, cy + dy + rad * np.sin(np.pi / 2 + ang)],
                    color=color, lw=1.0)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        mult = f", x{m['multiplicity']}" if m.get("multiplicity", 1) > 1 else ""
        ax.set_title(f"{kind}: {m['frequency_Hz']:.0f} Hz{mult}", fontsize=8)
    out.save(fig, "planetary_modes",
             "One mode of each kind of the planetary set (Lin and Parker 1999), the lowest above 0 Hz: grey the "
             "members at rest, coloured displaced by the mode's translation and turned by its rotation (spokes), "
             "scaled to show (sun blue, carrier orange, ring green, planets red). Rotational: the central members "
             "only turn; translational: they only move; planet: they stay at rest.")


def draw(folder, out):
    fig_interference(folder.summary, out)
    if folder.summary.get("planets"):
        fig_planetary_modes(folder.summary, out)
