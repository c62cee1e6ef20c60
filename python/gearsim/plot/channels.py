"""gearsim run with several channels: each mesh's learning curve, each channel's executed
input, and the actuator-to-mesh gain matrix H."""

import numpy as np

from .common import BASELINE, COLUMN_IN, CTRL_COLOR, legend_below, new_figure

CFILC = CTRL_COLOR["cf_ilc"]


def _rows(run):
    return [t for t in run["trials"] if t.get("trial", 0) >= 1]


def fig_channel_learning(run, out):
    """Each mesh's mesh-force and DTE AC RMS reduction over the trials, retained and rejected."""
    mc = run["multichannel"]
    rows = _rows(run)
    j = np.array([r["trial"] for r in rows])
    kept = np.array([bool(r["retained"]) for r in rows])
    sel = run["selected"]["tradeoff"]["trial"]
    meshes = mc["meshes"]
    fig, axes = new_figure(COLUMN_IN, 1.4 + 1.5 * len(meshes), len(meshes), 1, sharex=True, squeeze=False)
    for ax, mesh in zip(axes[:, 0], meshes):
        for key, style, label in (("I_mesh_force_rms_pct", "-o", "mesh-force AC RMS"),
                                  ("I_dte_rms_pct", "--^", "DTE AC RMS")):
            v = np.array([r["mesh_scores"][mesh][key] for r in rows])
            ax.plot(j[kept], v[kept], style, color=CFILC if key.startswith("I_mesh") else "tab:purple", ms=4,
                    lw=1.0, label=label + " (retained)")
            ax.plot(j[~kept], v[~kept], "x", color="tab:red", ms=6, mew=1.4)
        ax.plot([], [], "x", color="tab:red", ms=6, mew=1.4, label="rejected (rolled back)")
        if sel > 0:
            ax.axvline(sel, color="k", lw=0.6, ls=":")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_title(f"{mesh}", loc="left")
        ax.set_ylabel("reduction [%]")
        ax.set_xticks(j)
    axes[-1, 0].set_xlabel("learning trial j" + (f" (dotted: trade-off pick, trial {sel})" if sel > 0 else ""))
    legend_below(fig, axes[0, 0].get_legend_handles_labels()[0], ncol=2)
    out.save(fig, "fig_channel_learning",
             f"{mc['coordination'].capitalize()} learning on {len(mc['channels'])} channels: each mesh's mid-window "
             "reduction of its mesh-force and DTE AC RMS from its own baseline, trial by trial; a rejected trial "
             "(red) broke some mesh's acceptance limits and was rolled back.")


def fig_channel_inputs(run, tr, out):
    """Each channel's executed input at the trade-off trial, against its bounds."""
    mc = run["multichannel"]
    sel = run["selected"]["tradeoff"]["trial"]
    t = tr.groups["baseline"]["t"]
    chans = mc["channels"]
    fig, axes = new_figure(COLUMN_IN, 1.4 + 1.3 * len(chans), len(chans), 1, sharex=True, squeeze=False)
    for ax, c in zip(axes[:, 0], chans):
        u = tr.channels[c["actuator"]][sel]
        unit = c["unit"]
        suffix = "_kN" if unit == "kN" else "_N_m"
        ax.plot(t, u, color=CFILC, lw=0.6, label=f"executed input (trial {sel})")
        for b in ("u_min", "u_max"):
            ax.axhline(c[b + suffix], color=BASELINE, lw=0.8, ls="--")
        ax.plot([], [], color=BASELINE, lw=0.8, ls="--", label="amplitude bounds")
        ax.set_title(f"{c['actuator']} (learns from {c['feedback_mesh']})", loc="left")
        ax.set_ylabel(f"u [{unit}]")
    axes[-1, 0].set_xlabel("time [s]")
    legend_below(fig, axes[0, 0].get_legend_handles_labels()[0], ncol=2)
    out.save(fig, "fig_channel_inputs",
             "Each channel's executed input of the trade-off trial in its actuator's unit (kN on a line of action, "
             "N m on a body), with its amplitude bounds (dashed); the increment bound holds sample by sample.")


def fig_gain_matrix(run, out):
    """H: every mesh's DTE per unit of every channel's input (the in-phase part at the gain frequency)."""
    mc = run["multichannel"]
    H = np.array(mc["H_um_per_unit"], dtype=float)
    chans = [c["actuator"] + f"\n[µm/{c['unit']}]" for c in mc["channels"]]
    # colour: each entry against its column's largest, so a kN and an N m column compare
    scale = np.max(np.abs(H), axis=0)
    scale[scale == 0] = 1.0
    fig, axes = new_figure(COLUMN_IN, 1.2 + 0.55 * len(mc["meshes"]) + 0.6)
    ax = axes
    rel = H / scale
    rel[np.abs(rel) < 1e-9] = 0.0  # round-off of an exact zero (a force pair deflects its own mesh alone)
    im = ax.imshow(rel, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax.grid(False)
    for i in range(H.shape[0]):
        for k in range(H.shape[1]):
            text = "0" if rel[i, k] == 0.0 else f"{H[i, k]:.3g}"
            ax.text(k, i, text, ha="center", va="center", fontsize=7, color="w" if abs(rel[i, k]) > 0.6 else "k")
    ax.set_xticks(range(H.shape[1]))
    ax.set_xticklabels(chans)
    ax.set_yticks(range(H.shape[0]))
    ax.set_yticklabels(mc["meshes"])
    cb = fig.colorbar(im, ax=ax, fraction=0.05, pad=0.02)
    cb.set_label("H / column's largest |H|")
    out.save(fig, "fig_gain_matrix",
             f"The actuator-to-mesh gain matrix H of the {mc['coordination']} update: each mesh's DTE per unit of "
             f"each channel's input, the in-phase part of the linear drivetrain's response at "
             f"{mc['gain_frequency_Hz']:g} Hz (0: static); colours are each entry against its column's largest.")


def draw(run, tr, out):
    if not _rows(run):
        for name in ("fig_channel_learning", "fig_channel_inputs"):
            out.skip(name, "the run has no learning trials (--trials 0)")
    else:
        fig_channel_learning(run, out)
        sel = run["selected"]["tradeoff"]["trial"]
        if tr.channels and sel > 0:
            fig_channel_inputs(run, tr, out)
        else:
            out.skip("fig_channel_inputs", "no trade-off trial, or no executed inputs in the folder")
    fig_gain_matrix(run, out)
