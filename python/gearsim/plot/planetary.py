"""A planetary set's run: each planet's sun-planet and ring-planet mesh forces over one carrier
revolution (load sharing and mesh phasing at a glance), and the load-sharing study's factor
against a planet's position error."""

import numpy as np

from .common import COLUMN_IN, legend_below, new_figure

PLANET_COLORS = ["C0", "C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8", "C9"]


def _revolution(t, theta, a, b):
    """The samples of the last whole carrier revolution inside [a, b] s (theta turning up), or
    of the whole window when it holds less than one (whole: False)."""
    inside = np.flatnonzero((t >= a) & (t <= b))
    if len(inside) < 2 or theta[inside[-1]] - theta[inside[0]] < 2.0 * np.pi:
        return inside, False
    end = inside[-1]
    first = inside[np.flatnonzero(theta[end] - theta[inside] <= 2.0 * np.pi)[0]]
    return np.arange(first, end + 1), True


def _per_period(cycles, angle_deg, F):
    """The mean and the peak of F in each whole mesh period (cycles: the mesh's phase in mesh
    cycles from the start), at each period's mean carrier angle."""
    k = np.floor(cycles).astype(int)
    centres, mean, peak = [], [], []
    for b in range(k.min(), k.max()):  # whole periods only
        m = k == b
        if not m.any():
            continue
        centres.append(angle_deg[m].mean())
        mean.append(F[m].mean())
        peak.append(F[m].max())
    return np.array(centres), np.array(mean), np.array(peak)


def fig_planet_forces(run, tr, out):
    """One carrier revolution of every planet's mesh forces (per mesh period: mean and peak),
    and the sun-planet forces over three mesh periods, baseline, of the first set."""
    sets = run.get("setup", {}).get("drivetrain", {}).get("planetary_sets", [])
    base = tr.meshes.get("baseline", {})
    bodies = tr.bodies.get("baseline", {})
    if not sets or not base:
        out.skip("fig_planet_forces", "the run has no planetary set with its mesh traces (trace.h5)")
        return
    ps = sets[0]
    carrier = bodies.get(ps["carrier"], {}).get("theta")
    ring = bodies.get(ps["ring"], {}).get("theta")
    if carrier is None or ring is None:
        out.skip("fig_planet_forces", f"trace.h5 holds no angle of the carrier {ps['carrier']} or the ring {ps['ring']}")
        return
    t = tr.groups["baseline"]["t"]
    win = run["setup"]["windows"]
    # the ring mesh's phase in mesh cycles, Z_r (theta_c - theta_r) / 2 pi: a held ring's Z_r a
    # carrier turn, a turning ring's its own (the sun's mesh rolls at the same rate)
    rel = carrier - ring
    inside = np.flatnonzero((t >= win["mid_start_s"]) & (t <= win["mid_end_s"]))
    if len(inside) < 2:
        out.skip("fig_planet_forces", "the mid window holds no samples")
        return
    sense = 1.0 if carrier[inside[-1]] >= carrier[inside[0]] else -1.0  # the carrier may turn backwards
    if ps["teeth_ring"] * abs(rel[inside[-1]] - rel[inside[0]]) / (2 * np.pi) < 4.0:
        out.skip("fig_planet_forces", "the mid window holds fewer than four mesh periods (a held carrier, or a slow one)")
        return
    idx, whole = _revolution(t, sense * carrier, win["mid_start_s"], win["mid_end_s"])
    angle = np.degrees(sense * (carrier[idx] - carrier[idx[0]]))
    cycles = ps["teeth_ring"] * np.abs(rel[idx] - rel[idx[0]]) / (2 * np.pi)
    fig, axes = new_figure(COLUMN_IN, 5.0, 3, 1, squeeze=False)
    for kind, ax in (("sun_planet", axes[0, 0]), ("ring_planet", axes[1, 0])):
        for k, pl in enumerate(ps["planets"]):
            F = np.abs(base[pl[kind]]["F_mesh"][idx]) * 1e-3
            c, mean, peak = _per_period(cycles, angle, F)
            col = PLANET_COLORS[k % 10]
            ax.plot(c, mean, "-", color=col, lw=1.0)
            ax.plot(c, peak, ":", color=col, lw=0.8)
        ax.set_ylabel(f"{kind.replace('_', '-')}\nforce [kN]")
        ax.set_xlim(0, angle[-1])
    axes[1, 0].set_xlabel("carrier angle over the revolution [deg]")
    ax = axes[2, 0]
    sel = np.flatnonzero(cycles <= 3.0)
    for k, pl in enumerate(ps["planets"]):
        F = np.abs(base[pl["sun_planet"]]["F_mesh"][idx][sel]) * 1e-3
        ax.plot(angle[sel], F, "-", color=PLANET_COLORS[k % 10], lw=0.9,
                label=f"planet {k + 1} ({pl['angle_deg']:.0f}°), γ_s {pl['sun_phase_cycles']:.2f}")
    ax.set_xlabel("carrier angle, three mesh periods [deg]")
    ax.set_ylabel("sun-planet\nforce [kN]")
    (mean_key,) = ax.plot([], [], "-", color="0.3", lw=1.0, label="top: mean in a mesh period")
    (peak_key,) = ax.plot([], [], ":", color="0.3", lw=0.8, label="top: peak in a mesh period")
    handles = ax.get_legend_handles_labels()[0]
    legend_below(fig, [h for h in handles if h not in (mean_key, peak_key)] + [mean_key, peak_key], ncol=2)
    ls = run["trials"][0].get("load_sharing_factor", {}).get(ps["name"])
    what = "one whole carrier revolution" if whole else "the mid window (less than one carrier revolution)"
    share = f"; load-sharing factor {ls:.3f}" if ls is not None else ""
    out.save(fig, "fig_planet_forces",
             f"Planetary set {ps['name']}, baseline, over {what} at the end of the mid window: each planet's "
             f"sun-planet (top) and ring-planet (middle) mesh force, its mean (solid) and peak (dotted) in each "
             f"mesh period, a colour a planet; bottom, the sun-planet forces over three mesh periods, offset by "
             f"the mesh phasing ({ps['phasing']}, gamma_s in mesh cycles){share}.")


def fig_load_sharing(study, out):
    """The load-sharing factor against planet 1's tangential pin error, rigid and floating sun
    (the study of scripts/planetary_study.py)."""
    fig, ax = new_figure(COLUMN_IN, 2.6)
    for row, style in zip(study["series"], ("-o", "--s", ":^")):
        ax.plot(row["position_error_um"], row["load_sharing_factor"], style, ms=3.5, lw=1.0, label=row["label"])
    ax.axhline(1.0, color="k", lw=0.6)
    ax.set_xlabel("planet 1's tangential pin error [µm]")
    ax.set_ylabel("load-sharing factor")
    legend_below(fig, ax.get_legend_handles_labels()[0], ncol=1)
    out.save(fig, "planetary_load_sharing",
             "The load-sharing factor (largest planet's mean sun-planet force over the planets' mean, mid window) of "
             "the planetary example against planet 1's tangential pin error, with the sun on its 1e8 N/m bearing and "
             "floating on softer ones: a floating sun moves to even the planets out.")
