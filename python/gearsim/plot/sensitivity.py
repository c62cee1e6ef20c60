"""gearsim sensitivity: the indices of the headline outputs with their confidence bars (S1 and ST
for Sobol', mu* against sigma for Morris), and the order-resolved ST of the mesh-order amplitudes."""

import numpy as np

from .common import COLUMN_IN, legend_below, new_figure

HEADLINE = ["dte_ac_rms_um", "mesh_force_ac_rms_kN", "contact_loss_pct", "reengagements",
            "dte_suppression_pct", "force_suppression_pct", "y"]
LABEL = {"dte_ac_rms_um": "DTE AC RMS", "mesh_force_ac_rms_kN": "force AC RMS",
         "contact_loss_pct": "contact loss", "reengagements": "re-engagements",
         "dte_suppression_pct": "DTE reduction", "force_suppression_pct": "force reduction", "y": "Ishigami y"}
S1_COLOR, ST_COLOR = "tab:blue", "tab:orange"


def short(key):
    """A factor's name on a bar: its last path component (with its list index, if any)."""
    return key.rsplit(".", 1)[-1] if key.count(".") else key


def outputs_of(summary):
    return {o["metric"]: o for o in summary["sensitivity"]["outputs"]}


def panel_sobol(ax, out, keys, title):
    ax.set_title(title, loc="left")
    if not out["defined"]:
        ax.text(0.5, 0.5, "no indices:\n" + out["reason"], ha="center", va="center", transform=ax.transAxes, wrap=True)
        ax.set_yticks([])
        return
    f = {x["key"]: x for x in out["factors"]}
    y = np.arange(len(keys))
    h = 0.38
    ax.barh(y - h / 2, [f[k]["S1"] for k in keys], h, xerr=[f[k]["S1_conf"] for k in keys], color=S1_COLOR,
            error_kw={"lw": 0.7, "capsize": 1.5}, label="first order S1")
    ax.barh(y + h / 2, [f[k]["ST"] for k in keys], h, xerr=[f[k]["ST_conf"] for k in keys], color=ST_COLOR,
            error_kw={"lw": 0.7, "capsize": 1.5}, label="total ST")
    ax.set_yticks(y, [short(k) for k in keys])
    if not ax.yaxis_inverted():
        ax.invert_yaxis()
    ax.axvline(0, color="0.3", lw=0.6)
    ax.set_xlim(min(-0.05, ax.get_xlim()[0]), max(1.05, ax.get_xlim()[1]))


def panel_morris(ax, out, keys, title):
    ax.set_title(title, loc="left")
    f = {x["key"]: x for x in out["factors"]}
    for i, k in enumerate(keys):
        ax.errorbar(f[k]["mu_star"], f[k]["sigma"], xerr=f[k]["mu_star_conf"], fmt="o", ms=3.5, lw=0.7,
                    capsize=1.5, color=f"C{i % 10}", label=short(k))
    hi = max([f[k]["mu_star"] + f[k]["mu_star_conf"] for k in keys] + [f[k]["sigma"] for k in keys] + [1e-12])
    ax.plot([0, hi], [0, hi], color="0.6", ls=":", lw=0.8)
    ax.set_xlim(0, 1.08 * hi)
    ax.set_ylim(0, 1.08 * hi)
    ax.set_xlabel("μ* (per unit of the factor's range)")
    ax.set_ylabel("σ")


def fig_sensitivity(folder, out, name):
    s = folder.summary
    design = s["sensitivity"]["design"]
    keys = [p["key"] for p in design["params"]]
    outs = outputs_of(s)
    shown = [m for m in HEADLINE if m in outs]
    sobol = design["method"] == "sobol"
    ncols = 2 if len(shown) > 1 else 1
    nrows = (len(shown) + ncols - 1) // ncols
    height = 0.5 + nrows * (0.45 + (0.32 * len(keys) if sobol else 1.7))
    fig, axes = new_figure(2 * COLUMN_IN if ncols == 2 else COLUMN_IN, height, nrows, ncols, squeeze=False,
                           sharey=sobol)
    for i, m in enumerate(shown):
        ax = axes[i // ncols][i % ncols]
        title = f"({chr(97 + i)}) {LABEL.get(m, m)}"
        if sobol:
            panel_sobol(ax, outs[m], keys, title)
            if i % ncols:
                ax.tick_params(labelleft=False)
        elif outs[m]["defined"]:
            panel_morris(ax, outs[m], keys, title)
        if sobol and i + ncols >= len(shown):
            ax.set_xlabel("index")
    for j in range(len(shown), nrows * ncols):
        axes[j // ncols][j % ncols].set_visible(False)
    first = axes[0][0]
    handles = first.get_legend_handles_labels()[0]
    if sobol and handles:
        from matplotlib.lines import Line2D
        handles.append(Line2D([], [], color="k", lw=0.7, marker="|", ms=5,
                              label="bootstrap %d %% confidence" % round(100 * design["conf_level"])))
    if handles:
        legend_below(fig, handles, ncol=min(len(handles), 4))
    rows = design["rows"]
    what = (f"Sobol' indices from Saltelli's design, N = {design['samples']} base samples ({rows} runs): first-order "
            "S1 (the share of the output's variance a factor explains alone) and total ST (with all its "
            "interactions); ST - S1 is what the factor does through interactions"
            if sobol else
            f"Morris elementary effects, {design['samples']} trajectories on {design['levels']} levels ({rows} runs): "
            "μ* (the mean absolute effect over the factor's range) against σ (their spread: nonlinearity or "
            "interaction); above the dotted line the effect depends strongly on the other factors")
    out.save(fig, name, what + ". Factors: " + ", ".join(keys) + ".")


def fig_sensitivity_orders(folder, out, name):
    s = folder.summary
    design = s["sensitivity"]["design"]
    keys = [p["key"] for p in design["params"]]
    outs = outputs_of(s)
    fig, axes = new_figure(2 * COLUMN_IN, 2.3, 1, 2, squeeze=False)
    drawn = False
    for ax, (stem, unit, title) in zip(axes[0], (("dte_order_%d_um", "µm", "(a) DTE, mesh order k"),
                                              ("force_order_%d_kN", "kN", "(b) mesh force, mesh order k"))):
        ax.set_title(title, loc="left")
        for i, key in enumerate(keys):
            orders, st, conf = [], [], []
            for k in (1, 2, 3):
                o = outs.get(stem % k)
                if o and o["defined"]:
                    f = {x["key"]: x for x in o["factors"]}[key]
                    orders.append(k)
                    st.append(f["ST"])
                    conf.append(f["ST_conf"])
            if orders:
                drawn = True
                ax.errorbar(np.array(orders) + 0.06 * (i - (len(keys) - 1) / 2), st, yerr=conf, fmt="-o", ms=3, lw=0.9,
                            capsize=1.5, color=f"C{i % 10}", label=short(key))
        ax.set_xticks([1, 2, 3])
        ax.set_xlabel("mesh order k")
        ax.set_ylabel("total index ST")
        ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
    if not drawn:
        import matplotlib.pyplot as plt
        plt.close(fig)
        out.skip(name, f"{folder.dir}: no order amplitude has indices")
        return
    legend_below(fig, axes[0][0].get_legend_handles_labels()[0], ncol=min(len(keys), 4))
    out.save(fig, name, "Order-resolved sensitivity: the total Sobol' index of each factor on the amplitude of the "
                        "DTE and of the mesh force at mesh orders 1, 2 and 3 (mid window), with bootstrap confidence "
                        "bars. A factor that matters at the second order but not the first acts through the "
                        "nonlinearity (contact loss), not the linear mesh response.")


def draw(folder, out, suffix=""):
    s = folder.summary
    if "sensitivity" not in s:
        out.skip("fig_sensitivity" + suffix, f"{folder.dir}: a shard of a study; its indices come with gearsim merge")
        return
    fig_sensitivity(folder, out, "fig_sensitivity" + suffix)
    if s["sensitivity"]["design"]["method"] == "sobol" and "model" not in s:
        fig_sensitivity_orders(folder, out, "fig_sensitivity_orders" + suffix)
