"""gearsim run: the task (Figure 2), the learning trials (3, 4), the trade-off trial against the
baseline (5, 6), its order spectra (13) and the Campbell map (14)."""

import numpy as np

from . import channels, planetary

from .common import (BASELINE, COLUMN_IN, CTRL_COLOR, Traces, legend_below, new_figure, place_labels, setup_of,
                     window_mask)

PROFILE_TITLE = {"three_stage": "Three-stage variable-speed task", "constant": "Constant-speed task",
                 "table": "Tabulated speed profile"}
CFILC = CTRL_COLOR["cf_ilc"]


def learning_rows(run):
    return [t for t in run["trials"] if t.get("trial", 0) >= 1]


def tradeoff_trial(run):
    return run["selected"]["tradeoff"]["trial"]


def mid_window_name(profile):
    return "mid-transient window" if profile == "three_stage" else "mid window"


# ---------------------------------------------------------------- Figure 2: the task

def raised_cosine(t, a0, a1, r):
    w = np.where((t >= a0) & (t <= a1), 1.0, 0.0)
    if r > 0:
        up, down = (t >= a0) & (t < a0 + r), (t > a1 - r) & (t <= a1)
        w[up] = 0.5 * (1 - np.cos(np.pi * (t[up] - a0) / r))
        w[down] = 0.5 * (1 - np.cos(np.pi * (a1 - t[down]) / r))
    return w


def fig2_task(run, tr, out):
    g = tr.groups["baseline"]
    t, rpm = g["t"], g["omega_avg"] * 60 / (2 * np.pi)
    profile, mid_a, mid_b, steady = setup_of(run)
    fig, ax = new_figure(COLUMN_IN, 2.9)
    line, = ax.plot(t, rpm, color="k", lw=1.2, label="prescribed mean speed (left axis)")
    mid = ax.axvspan(mid_a, mid_b, color="tab:orange", alpha=0.3, lw=0,
                     label=f"{mid_window_name(profile)} {mid_a:.2f}–{mid_b:.2f} s")
    st = ax.axvspan(steady, t[-1], color="tab:blue", alpha=0.13, lw=0, label=f"steady window t ≥ {steady:.2f} s")
    handles = [line, mid, st]
    lw = run.get("setup", {}).get("learning_window")
    caption_w = ""
    if lw:
        a0, a1, r = lw["start_s"], lw["end_s"], lw["ramp_s"]
        ax2 = ax.twinx()
        tw = np.linspace(0, t[-1], 2001)
        wl, = ax2.plot(tw, raised_cosine(tw, a0, a1, r), color="tab:green", lw=1.0, ls="--",
                       label="learning window w (right axis)")
        ax2.set_ylim(0, 1.05)
        ax2.set_yticks([0, 0.5, 1])
        ax2.set_ylabel("learning window w [-]", color="tab:green")
        ax2.tick_params(axis="y", colors="tab:green")
        ax2.grid(False)
        handles.append(wl)
        caption_w = (f" Dashed green, right axis: the raised-cosine learning window w (support {a0:g}–{a1:g} s, "
                     f"plateau {a0 + r:g}–{a1 - r:g} s).")
    ax.set_xlim(0, t[-1])
    ax.set_ylim(0, rpm.max() * 1.08)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("mean speed [rpm]")
    ax.set_title(f"{PROFILE_TITLE.get(profile, profile)} and evaluation windows")
    legend_below(fig, handles, ncol=1)
    out.save(fig, "fig02_task",
             f"The prescribed mean pinion speed of the {profile.replace('_', '-')} task; shaded: the "
             f"{mid_window_name(profile)} ({mid_a:.2f}–{mid_b:.2f} s) and the steady window "
             f"(t ≥ {steady:.2f} s) the metrics are taken over." + caption_w)


# ---------------------------------------------------------------- Figure 3: the trials

def fig3_improvement(run, out):
    rows = learning_rows(run)
    j = np.array([r["trial"] for r in rows])
    acc = np.array([bool(r["accepted"]) for r in rows])
    sel = tradeoff_trial(run)
    keys = [("I_dte_rms_pct", "(a) DTE AC RMS"), ("I_mesh_force_rms_pct", "(b) mesh-force AC RMS"),
            ("I_dte_p2p_pct", "(c) DTE peak-to-peak"), ("I_mesh_force_p2p_pct", "(d) mesh-force peak-to-peak")]
    fig, axes = new_figure(5.0, 4.3, 2, 2, sharex=True)
    for ax, (k, title) in zip(axes.flat, keys):
        v = np.array([r[k] for r in rows])
        ax.axhline(0, color="k", lw=0.6)
        ax.plot(j[acc], v[acc], "-o", color=CFILC, ms=4, label="accepted (joined)")
        ax.plot(j[~acc], v[~acc], "x", color="tab:red", ms=6, mew=1.5, label="rejected (rolled back)")
        if sel > 0:
            ax.plot([sel], [rows[sel - 1][k]], "s", mfc="none", mec="k", ms=9, mew=1.0,
                    label=f"trade-off (trial {sel})")
        ax.set_title(title)
        ax.set_xticks(j)
    for ax in axes[:, 0]:
        ax.set_ylabel("improvement [%]")
    for ax in axes[1]:
        ax.set_xlabel("learning trial j")
    legend_below(fig, axes[0, 0].get_legend_handles_labels()[0], ncol=2)
    out.save(fig, "fig03_improvement",
             "Mid-window improvement of each bounded force-learning trial over the baseline (positive: better); "
             "the line joins the trials that were kept, a rejected trial was rolled back.")


# ---------------------------------------------------------------- Figure 4: cost

def input_rate_rms(u, fs, steady_start):
    k0 = int(round(steady_start * fs))
    du = np.diff(u) * fs
    return float(np.sqrt(np.mean(du[max(0, k0 - 1):] ** 2)))


def fig4_cost(run, tr, out):
    rows = learning_rows(run)
    fs = tr.rate()
    j = np.array([r["trial"] for r in rows])
    s = np.array([r["S_RMS"] for r in rows])
    hf = np.array([r["u_hf_rms_kN"] for r in rows])
    cu = np.array([r["C_u"] for r in rows])
    steady = setup_of(run)[3]
    rate = (np.array([input_rate_rms(tr.u_exec[r["trial"]], fs, steady) for r in rows])
            if tr.u_exec is not None else None)
    acc = np.array([bool(r["accepted"]) for r in rows])
    sel = tradeoff_trial(run)
    panels = [(hf, "high-frequency input RMS u_HF", "kN", "(a) high-frequency content"),
              (rate, f"input-rate RMS, t ≥ {steady:g} s", "kN/s", "(b) input rate"),
              (cu, "combined input cost C_u", "-", "(c) combined cost")]
    fig, axes = new_figure(5.0, 4.6, 2, 2, sharey=True)
    axes = axes.flat
    drawn = []
    for ax, (x, label, unit, title) in zip(axes, panels):
        if x is None:
            ax.set_visible(False)
            continue
        ax.plot(x[acc], s[acc], "o", color=CFILC, ms=4, label="accepted")
        ax.plot(x[~acc], s[~acc], "x", color="tab:red", ms=6, mew=1.5, label="rejected")
        if sel > 0:
            ax.plot([x[sel - 1]], [s[sel - 1]], "o", mfc="none", mec="k", ms=10, mew=1.0,
                    label=f"trade-off (trial {sel})")
        # decades apart (the early trials' u_HF is a thousandth of the late ones'): a log axis
        if x.min() > 0 and x.max() / x.min() > 30:
            ax.set_xscale("log")
            ax.set_xlabel(f"{label} [{unit}]")
        else:
            ax.set_xlabel(scaled_label(ax.xaxis, x, label, unit))
        ax.margins(0.12)
        ax.set_title(title)
        drawn.append((ax, x))
    axes[0].set_ylabel("mid-window score S_RMS [%]")
    axes[2].set_ylabel("mid-window score S_RMS [%]")
    axes[1].tick_params(labelleft=True)
    axes[3].axis("off")
    axes[3].legend(*axes[0].get_legend_handles_labels(), loc="center", title="learning trial j (numbers)")
    for ax, x in drawn:
        rings = [([x[sel - 1]], [s[sel - 1]], 11)] if sel > 0 else []
        place_labels(ax, x, s, [str(v) for v in j], [(x, s, 6.5)] + rings)
    note = ""
    if (~acc).any() and cu[~acc].max() > 1.0:
        note = " A rejected trial's C_u can exceed 1: its measures are divided by the kept trials' largest."
    out.save(fig, "fig04_cost",
             "Mid-window score S_RMS of each learning trial (its number beside it) against the input's cost: (a) "
             "the RMS of its high-frequency part, (b) the RMS of its rate over the steady window, (c) the combined "
             "cost C_u = 0.6 u_HF/max + 0.4 jerk/max; the ring marks the trade-off selection"
             + (", log axes where the trials span decades." if any(a.get_xscale() == "log" for a, _ in drawn)
                else ".") + note)


# ---------------------------------------------------------------- Figure 5: overlays

def fig5_overlay(run, tr, out):
    b, c = tr.groups["baseline"], tr.groups["tradeoff"]
    profile, mid_a, mid_b, _ = setup_of(run)
    m = window_mask(b["t"], mid_a, mid_b)
    sel = tradeoff_trial(run)
    fig, axes = new_figure(COLUMN_IN, 3.9, 2, 1, sharex=True)
    for ax, key, scale, label, title in ((axes[0], "x_rel", 1e6, "DTE, AC part [µm]", "(a) dynamic transmission error"),
                                         (axes[1], "F_mesh", 1e-3, "mesh force, AC part [kN]", "(b) mesh force")):
        # the baseline wide and light under the controlled trace, so both stay visible
        for g, name, col, lw in ((b, "baseline (no control)", BASELINE, 1.6),
                                 (c, f"CF-ILC trade-off (trial {sel})", CFILC, 0.7)):
            y = g[key][m] * scale
            ax.plot(g["t"][m], y - y.mean(), color=col, lw=lw, label=name)
        ax.set_ylabel(label)
        ax.set_title(title)
        ax.set_xlim(mid_a, mid_b)
    axes[1].set_xlabel("time t [s]")
    legend_below(fig, axes[0].get_legend_handles_labels()[0], ncol=2)
    out.save(fig, "fig05_overlay",
             f"AC parts of (a) the DTE and (b) the mesh force over the {mid_window_name(profile)} "
             f"({mid_a:.2f}–{mid_b:.2f} s): the baseline (wide, grey) under the CF-ILC trade-off trial {sel} (blue).")


# ---------------------------------------------------------------- Figure 6: the input

def envelope(t, y, bins):
    """The min and max of y in each of `bins` equal time slices: a dense trace drawn as its envelope."""
    n = len(y) // bins * bins
    if n < bins:
        return t, y, y
    tb = t[:n].reshape(bins, -1).mean(axis=1)
    yb = y[:n].reshape(bins, -1)
    return tb, yb.min(axis=1), yb.max(axis=1)


def scaled_label(axis, v, label, unit):
    """An axis label with the power of ten its ticks leave out (never an offset on the axis)."""
    from matplotlib.ticker import FuncFormatter
    p = decade(v)
    if unit == "-" or -2 <= p <= 3:
        return f"{label} [{unit}]"
    axis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 10.0 ** p:g}"))
    return f"{label} [$10^{{{p}}}$ {unit}]"


def decade(v):
    """The power of ten that brings max |v| into 1 .. 10, for an axis label's unit."""
    m = float(np.max(np.abs(v))) if len(v) else 0.0
    return int(np.floor(np.log10(m))) if m > 0 else 0


def fig6_input(run, tr, out):
    sel = tradeoff_trial(run)
    u = tr.u_exec[sel]
    fs = tr.rate()
    t = np.arange(len(u)) / fs
    du = np.concatenate([[0.0], np.diff(u)])
    jerk = np.concatenate([[0.0, 0.0], (u[2:] - 2 * u[1:-1] + u[:-2]) * fs * fs])
    _, _, _, steady_start = setup_of(run)
    detail = (t >= steady_start) & (t <= steady_start + 0.1)
    p = decade(jerk)
    series = [(u, "force u [kN]", "force u"), (du, "increment [kN]", "increment Δu"),
              (jerk / 10.0 ** p, f"jerk [$10^{{{p}}}$ kN/s²]" if p else "jerk [kN/s²]", "jerk")]
    fig, axes = new_figure(5.0, 5.6, 3, 2)
    tags = "abcdef"
    bounds = run.get("input_bounds", {})
    lines = [[bounds.get("u_max_kN"), bounds.get("u_min_kN")],
             [bounds.get("du_max_kN"), -bounds["du_max_kN"] if bounds.get("du_max_kN") is not None else None], []]
    for i, (y, label, name) in enumerate(series):
        tb, lo, hi = envelope(t, y, 500)
        axes[i, 0].fill_between(tb, lo, hi, color=CFILC, lw=0.4, edgecolor=CFILC)
        axes[i, 0].set_xlim(0, t[-1])
        axes[i, 0].set_title(f"({tags[2 * i]}) {name}")
        axes[i, 1].plot(t[detail], y[detail], lw=0.8, color=CFILC)
        axes[i, 1].set_xlim(steady_start, steady_start + 0.1)
        axes[i, 1].set_title(f"({tags[2 * i + 1]}) {name}, detail")
        axes[i, 0].set_ylabel(label)
        for ax in axes[i]:
            for v in lines[i]:
                if v is not None:
                    ax.axhline(v, color="tab:red", ls="--", lw=0.8)
    for ax in axes[2]:
        ax.set_xlabel("time t [s]")
    out.save(fig, "fig06_input",
             f"The equivalent line-of-action force u of the trade-off trial {sel}: the force, its increment per "
             "sample Δu = u[k] − u[k−1] and its second difference per sample time squared (jerk), over the whole "
             "trial (left: the min–max envelope of each of 500 time slices) and in detail over "
             f"{steady_start:.2f}–{steady_start + 0.1:.2f} s, the start of the steady window (right); dashed red: "
             "the bounds.")


# ---------------------------------------------------------------- Figure 13: order spectra

def fig13_orders(run, tr, out):
    sel = tradeoff_trial(run)
    groups = [("baseline", "baseline (no control)", BASELINE, 1.4)]
    if "tradeoff" in tr.order_spectra:
        groups.append(("tradeoff", f"CF-ILC trade-off (trial {sel})", CFILC, 0.8))
    spec = tr.order_spectra
    z = run.get("setup", {}).get("teeth_pinion") or 25
    o = spec["baseline"][0]
    # up to the highest order with content (a thousandth of the largest), past a half mesh order
    top = max(spec[g][0][spec[g][i] > 1e-3 * spec[g][i].max()].max() for g, *_ in groups for i in (1, 2))
    kmax = max(1, int(np.ceil(top / z - 0.25)))
    fig, axes = new_figure(COLUMN_IN, 3.9, 2, 1, sharex=True)
    for ax, idx, unit, title in ((axes[0], 1, "DTE [µm]", "(a) dynamic transmission error"),
                                 (axes[1], 2, "mesh force [kN]", "(b) mesh force")):
        peak = max(spec[g][idx].max() for g, *_ in groups)
        for g, label, col, lw in groups:
            ax.semilogy(spec[g][0], np.maximum(spec[g][idx], peak * 1e-5), color=col, lw=lw, label=label)
        for k in range(1, kmax + 1):
            ax.axvline(k * z, color="tab:red", ls=":", lw=0.7, zorder=0,
                       label="mesh orders k Z_p" if k == 1 else None)
        ax.set_ylim(peak * 1e-5, peak * 3)
        ax.set_ylabel(unit)
        ax.set_title(title)
    revs = 1.0 / max(1e-9, o[1])
    axes[1].set_xlim(0, (kmax + 0.5) * z)
    axes[1].set_xticks([k * z for k in range(0, kmax + 1)])
    axes[1].set_xlabel("order of the pinion rotation [-]")
    legend_below(fig, axes[0].get_legend_handles_labels()[0], ncol=2)
    out.save(fig, "fig13_order_spectrum",
             f"Amplitude spectra over the mid window against the order of the pinion rotation (the traces resampled "
             f"on the mean phase; {revs:.0f} whole revolutions, so a resolution of 1/{revs:.0f} order; Z_p = {z}), "
             f"the baseline (wide, grey) under the trade-off trial, on a log scale; dotted: the mesh orders, "
             f"shown up to order {(kmax + 0.5) * z:g}, past which there is no content above 10⁻³ of the peak.")


# ---------------------------------------------------------------- Figure 14: Campbell map

def stft(t, y, seg):
    """Magnitude STFT with a Hann window of seg samples, half overlap: times, frequencies, |Y|."""
    fs = 1.0 / (t[1] - t[0])
    hop = seg // 2
    w = np.hanning(seg)
    starts = np.arange(0, len(y) - seg + 1, hop)
    frames = np.stack([(y[s:s + seg] - y[s:s + seg].mean()) * w for s in starts])
    spec = np.abs(np.fft.rfft(frames, axis=1)) * 2.0 / w.sum()
    return t[starts + seg // 2], np.fft.rfftfreq(seg, 1.0 / fs), spec.T


def fig14_campbell(run, tr, out):
    import matplotlib.patheffects as pe
    z = run.get("setup", {}).get("teeth_pinion") or 25
    sel = tradeoff_trial(run)
    panels = [("baseline", "(a) baseline (no control)"), ("tradeoff", f"(b) CF-ILC trade-off (trial {sel})")]
    fs = tr.rate()
    seg = 1024 if len(tr.groups["baseline"]["t"]) > 4096 else 256
    maps = {g: stft(tr.groups[g]["t"], tr.groups[g]["F_mesh"] * 1e-3, seg) for g, _ in panels}
    vmax = max(m[2].max() for m in maps.values())
    orders = 3  # the mesh orders the summary fits
    wmax = max(tr.groups[g]["omega_avg"].max() for g, _ in panels)
    fmax = min(0.5 * fs, 1.12 * orders * z * wmax / (2 * np.pi))
    fig, axes = new_figure(COLUMN_IN, 4.3, 2, 1, sharex=True)
    for ax, (g, title) in zip(axes, panels):
        tt, ff, spec = maps[g]
        dt = tt[1] - tt[0] if len(tt) > 1 else seg / fs
        im = ax.pcolormesh(tt, ff, 20 * np.log10(np.maximum(spec, vmax * 1e-4) / vmax), shading="nearest",
                           cmap="magma", vmin=-60, vmax=0, rasterized=True)
        t = tr.groups[g]["t"]
        w = tr.groups[g]["omega_avg"]
        span = (t >= tt[0] - dt / 2) & (t <= tt[-1] + dt / 2)
        for k in range(1, orders + 1):
            f_k = k * z * w[span] / (2 * np.pi)
            ax.plot(t[span], f_k, color="w", lw=0.5, ls=(0, (4, 4)), alpha=0.7)
            # the label above the line's highest point, clear of the ridge below it
            i = int(np.argmax(f_k))
            ax.annotate(f"{k}×", (t[span][i], f_k[i]), xytext=(0, 4), textcoords="offset points", ha="center",
                        va="bottom", color="w", path_effects=[pe.withStroke(linewidth=1.5, foreground="k")])
        ax.set_xlim(tt[0] - dt / 2, tt[-1] + dt / 2)
        ax.set_ylim(0, fmax)
        ax.grid(False)
        ax.set_title(title)
        ax.set_ylabel("frequency [Hz]")
    axes[1].set_xlabel("time t [s]")
    fig.colorbar(im, ax=axes, label="mesh force [dB re the largest]", aspect=30)
    out.save(fig, "fig14_campbell",
             f"Campbell map of the mesh force (STFT, {1e3 * seg / fs:.0f} ms Hann window, half overlap; the time "
             f"axis spans the window centres) of (a) the baseline and (b) the trade-off trial; dashed: the mesh orders "
             f"k Z_p ω_avg/2π, k = 1–{orders}, the frequency axis up to the highest of them with a margin.")


# ---------------------------------------------------------------- the family

def fig_meshes(run, tr, out):
    """A drivetrain: every mesh's DTE, baseline and trade-off, one panel a mesh, in config order."""
    base = tr.meshes["baseline"]
    sel = tradeoff_trial(run)
    trade = tr.meshes.get("tradeoff") if sel > 0 else None
    names = [m["name"] for m in run["trials"][0].get("meshes", [])] or list(base)
    t = tr.groups["baseline"]["t"]
    fig, axes = new_figure(COLUMN_IN, 1.5 + 1.3 * len(names), len(names), 1, sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        x0 = base[name]["x_rel"] * 1e6
        ax.plot(t, x0 - np.median(x0), color=BASELINE, lw=0.8, label="baseline")
        if trade is not None:
            x1 = trade[name]["x_rel"] * 1e6
            ax.plot(t, x1 - np.median(x0), color=CFILC, lw=0.5, label=f"CF-ILC trade-off (trial {sel})")
        m = next((m for m in run["trials"][0].get("meshes", []) if m["name"] == name), None)
        # long names (a planetary set's ps1.sun_planet1) take the short form
        long = len(name) > 10
        label = f"{name}" + ((f": {m['dte_ac_rms_um']:.2f} µm, {m['contact_loss_pct']:.1f} % loss" if long else
                              f": {m['dte_ac_rms_um']:.2f} µm AC RMS, {m['contact_loss_pct']:.1f} % loss (mid window)")
                             if m else "")
        ax.set_title(label, loc="left")
        ax.set_ylabel("DTE − median [µm]")
    axes[-1, 0].set_xlabel("time [s]")
    legend_below(fig, axes[0, 0].get_legend_handles_labels()[0], ncol=2)
    learning = run.get("setup", {}).get("learning_mesh") or names[0]
    out.save(fig, "fig_meshes",
             "Each mesh's dynamic transmission error (its deflection along its line of action, the baseline's median "
             f"removed) over the task, baseline (grey) and the trade-off trial, one panel a mesh in config order; the "
             f"learner acts on and measures {learning}; the figures in the titles are the baseline's DTE AC RMS and "
             "contact loss, mid window.")


def draw(folder, out):
    run, d = folder.summary, folder.dir
    tr = Traces(d)
    if "multichannel" in run and tr.channels:
        # the figures of one input show the first channel's (h5py lists a group's members by name)
        tr.u_exec = tr.channels.get(run["multichannel"]["channels"][0]["actuator"], tr.u_exec)
    fig2_task(run, tr, out)
    if "baseline" in tr.meshes:
        fig_meshes(run, tr, out)
    if run.get("setup", {}).get("drivetrain", {}).get("planetary_sets"):
        planetary.fig_planet_forces(run, tr, out)
    if "multichannel" in run:
        channels.draw(run, tr, out)
    rows = learning_rows(run)
    none = "the run has no learning trials (--trials 0)"
    if rows:
        fig3_improvement(run, out)
        fig4_cost(run, tr, out)
    else:
        out.skip("fig03_improvement", none)
        out.skip("fig04_cost", none)
    have_tradeoff = rows and "tradeoff" in tr.groups and tradeoff_trial(run) > 0
    why = none if not rows else "no trade-off trial in the traces (it fell back to the baseline)"
    if have_tradeoff:
        fig5_overlay(run, tr, out)
    else:
        out.skip("fig05_overlay", why)
    if rows and tr.u_exec is not None:
        fig6_input(run, tr, out)
    else:
        out.skip("fig06_input", none if not rows else f"{d} holds no executed input (u_exec)")
    if "baseline" in tr.order_spectra:
        fig13_orders(run, tr, out)
    else:
        out.skip("fig13_order_spectrum", f"{d} holds no order spectrum (it needs trace.h5, not CSV traces)")
    if have_tradeoff:
        fig14_campbell(run, tr, out)
    else:
        out.skip("fig14_campbell", why)
