"""gearsim ablate: Table 2 as bars (Figure 7) and on the DTE / mesh-force plane (Figure 8),
with the paper's values and, from a compare folder, the controllers' rows."""

import numpy as np

from .common import (CTRL_COLOR, GEARSIM, PAPER_EDGE, PAPER_FILL, VIBRO, legend_below, new_figure, pyplot, say)

ABL_ORDER = ["full", "no_backlash", "no_contact_nonlinearity", "no_tvms", "no_contact_damping",
             "no_speed_resistance", "combined_removal"]
ABL_SHORT = {"no_contact_nonlinearity": "no contact nonlin.", "no_speed_resistance": "no speed resist."}
ABL_NAME = {"full": "full model", "no_backlash": "no backlash", "no_contact_nonlinearity": "no contact nonlinearity",
            "no_tvms": "no TVMS", "no_contact_damping": "no contact damping",
            "no_speed_resistance": "no speed resistance", "combined_removal": "combined removal",
            "pid": "traditional PID", "incremental_pid": "incremental PID", "cf_ilc": "CF-ILC trade-off"}
METRICS = [("dte_ac_rms_um", "(a) DTE AC RMS", "DTE AC RMS [µm]", 0),
           ("mesh_force_ac_rms_kN", "(b) mesh-force AC RMS", "mesh-force AC RMS [kN]", 1),
           ("contact_loss_pct", "(c) contact-loss rate", "contact-loss rate [%]", 2),
           ("reengagements", "(d) re-engagements", "re-engagements [-]", 3)]


def rows_of(abl, cmp, paper):
    """(key, ours, paper's row or None, colour) for every bar group, the controllers last."""
    rows = []
    for c in ABL_ORDER:
        o = abl["cases"][c]
        rows.append((c, o, paper["table2"][c] if paper else None, VIBRO if o.get("vibro_impact") else GEARSIM))
    if cmp:
        pap = {"pid": paper["pid"] if paper else None, "incremental_pid": None,
               "cf_ilc": paper["cf_ilc_table2"] if paper else None}
        for k in ("pid", "incremental_pid", "cf_ilc"):
            rows.append((k, cmp["controllers"][k], pap[k], CTRL_COLOR[k]))
    return rows


def fig7_ablation(abl, out, paper, cmp=None):
    from matplotlib.patches import Patch
    plt = pyplot()
    rows = rows_of(abl, cmp, paper)
    y = np.arange(len(rows))
    fig, axes = new_figure(5.6, 6.2, 2, 2, sharey=True)
    clipped_any = False
    for ax, (k, title, xlabel, pi) in zip(axes.flat, METRICS):
        ours = np.array([o[k] for _, o, _, _ in rows], dtype=float)
        pap = np.array([np.nan if p is None else p[pi] for _, _, p, _ in rows], dtype=float)
        # one outlier (combined removal) would flatten every other row: the axis ends past the
        # others, the outlier's bar is cut and carries its value
        rest = np.concatenate([ours[[c != "combined_removal" for c, *_ in rows]],
                               pap[[c != "combined_removal" for c, *_ in rows]]])
        rest = rest[np.isfinite(rest)]
        tight = [o["check"]["metrics"][k]["tight_value"] for _, o, _, _ in rows
                 if o.get("check") and o.get("vibro_impact") and k in o["check"]["metrics"]]
        full = np.nanmax(np.concatenate([ours, pap, tight]))
        lim = 1.18 * rest.max() if rest.size and rest.max() > 0 and full > 1.6 * rest.max() else 1.1 * full
        ax.barh(y - 0.2, np.minimum(ours, lim), 0.4, color=[c for *_, c in rows], zorder=2)
        ax.barh(y + 0.2, np.minimum(np.nan_to_num(pap), lim), 0.4, color=PAPER_FILL, edgecolor=PAPER_EDGE,
                lw=0.5, hatch="////", zorder=2)
        nd = 0 if k == "reengagements" else 1
        for yi, v, p in zip(y, ours, pap):
            if v > lim or (np.isfinite(p) and p > lim):
                clipped_any = True
                ax.text(lim * 0.985, yi, f"{v:.{nd}f} / {p:.{nd}f} ›" if np.isfinite(p) else f"{v:.{nd}f} ›",
                        ha="right", va="center", zorder=4,
                        bbox={"boxstyle": "round,pad=0.15", "fc": "w", "ec": "none", "alpha": 0.85})
            # a zero is drawn, not left out: a stroke at the axis
            for yy, vv in ((yi - 0.2, v), (yi + 0.2, p)):
                if np.isfinite(vv) and vv == 0:
                    ax.plot([0, 0], [yy - 0.17, yy + 0.17], color="k", lw=2.0, solid_capstyle="butt", zorder=4,
                            clip_on=False)
        # the vibro-impact rows: their spread between the tolerances and the tightened ones
        for yi, (c, o, _, _) in zip(y, rows):
            chk = o.get("check")
            if chk and o.get("vibro_impact") and k in chk["metrics"]:
                a, b = o[k], chk["metrics"][k]["tight_value"]
                if max(a, b) < lim:
                    ax.errorbar([0.5 * (a + b)], [yi - 0.2], xerr=[[abs(a - b) / 2]], color="k", capsize=2,
                                lw=0.8, zorder=3)
        ax.set_xlim(0, lim)
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.grid(axis="y", visible=False)
    axes[0, 0].set_yticks(y, [ABL_NAME[c] for c, *_ in rows])
    axes[0, 0].invert_yaxis()
    handles = [Patch(color=GEARSIM, label="gearsim, uncontrolled"),
               Patch(color=VIBRO, label="gearsim, vibro-impact row")]
    if cmp:
        handles += [Patch(color=CTRL_COLOR[k], label="gearsim, " + ABL_NAME[k]) for k in ("pid", "incremental_pid",
                                                                                          "cf_ilc")]
    if paper:
        handles.append(Patch(facecolor=PAPER_FILL, edgecolor=PAPER_EDGE, hatch="////", lw=0.5,
                             label="paper (Table 2)"))
    checked = any(o.get("check") and o.get("vibro_impact") for _, o, _, _ in rows)
    if checked:
        handles.append(plt.Line2D([], [], color="k", marker="|", lw=0.8, label="10× tighter tolerances"))
    legend_below(fig, handles, ncol=2)
    out.save(fig, "fig07_ablation",
             "Table 2 as bars: the uncontrolled ablation cases"
             + (", then the traditional and incremental PID and the CF-ILC trade-off trial (from the compare folder)"
                if cmp else "")
             + "; gearsim (solid) above the paper's value (hatched; the paper has no incremental PID)."
             + (" A bar cut at the axis' end carries its values, gearsim / paper (›): the combined removal would "
                "otherwise flatten every other row." if clipped_any else "")
             + " A zero is a short black stroke at the axis."
             + (" Orange: a vibro-impact row, whose metrics move with the integrator's tolerances, so only its regime "
                "is meaningful; its error bar spans the value under the default and the 10× tighter tolerances "
                "(--check)." if checked else " Orange: a vibro-impact row (only its regime is meaningful)."))


CASE_COLOR = {"full": "k", "no_backlash": "tab:brown", "no_contact_nonlinearity": "tab:brown", "no_tvms": "tab:green",
              "no_contact_damping": VIBRO, "no_speed_resistance": "tab:olive", "combined_removal": "tab:red",
              "cf_ilc": CTRL_COLOR["cf_ilc"]}


def case_points(abl, cmp, paper):
    """The cases on the plane, coinciding ones (within 0.4 % in both coordinates, ours and the
    paper's) merged into one entry named by both."""
    pts = []
    for c in ABL_ORDER:
        o = abl["cases"][c]
        pts.append([c, ABL_NAME[c], o["dte_ac_rms_um"], o["mesh_force_ac_rms_kN"],
                    paper["table2"][c][:2] if paper else None])
    if cmp:
        o = cmp["controllers"]["cf_ilc"]
        pts.append(["cf_ilc", ABL_NAME["cf_ilc"], o["dte_ac_rms_um"], o["mesh_force_ac_rms_kN"],
                    paper["cf_ilc_table2"][:2] if paper else None])

    def near(a, b, rel=0.004):
        return abs(a - b) <= rel * abs(a)

    merged = []
    for p in pts:
        for m in merged:
            same_paper = p[4] is None or (near(m[4][0], p[4][0]) and near(m[4][1], p[4][1]))
            if near(m[2], p[2]) and near(m[3], p[3]) and same_paper:
                m[1] += " = " + ABL_SHORT.get(p[0], p[1])
                break
        else:
            merged.append(list(p))
    return merged


def fig8_map(abl, out, paper, cmp=None):
    from matplotlib.patches import Rectangle
    plt = pyplot()
    pts = case_points(abl, cmp, paper)
    zoom = [p for p in pts if p[2] < 30]
    fig, axes = new_figure(5.0, 3.6, 1, 2, gridspec_kw={"width_ratios": [1, 1.25]})
    for ax, shown in ((axes[0], pts), (axes[1], zoom)):
        for c, name, x, f, pp in shown:
            col = CASE_COLOR.get(c, GEARSIM)
            if pp is not None:
                ax.plot([x, pp[0]], [f, pp[1]], color=col, lw=0.6, alpha=0.7, zorder=1)
                ax.plot(pp[0], pp[1], "s", mfc="w", mec=col, ms=5, mew=1.0, zorder=2)
            ax.plot(x, f, "o", color=col, ms=5, zorder=3)
        ax.set_xlabel("DTE AC RMS [µm]")
        ax.margins(0.08)
    axes[0].set_ylabel("mesh-force AC RMS [kN]")
    # the cluster (b) magnifies, outlined in (a)
    xs = [v for p in zoom for v in ([p[2]] + ([p[4][0]] if p[4] else []))]
    fs = [v for p in zoom for v in ([p[3]] + ([p[4][1]] if p[4] else []))]
    if xs:
        x0, x1, f0, f1 = min(xs), max(xs), min(fs), max(fs)
        mx, mf = 0.08 * (x1 - x0) + 0.3, 0.08 * (f1 - f0) + 0.03
        axes[0].add_patch(Rectangle((x0 - mx, f0 - mf), x1 - x0 + 2 * mx, f1 - f0 + 2 * mf, fill=False,
                                    ls="--", lw=0.7, ec="0.3", zorder=0))
        axes[0].annotate("(b)", (x1 + mx, f1 + mf), xytext=(2, 2), textcoords="offset points", ha="left",
                         va="bottom", color="0.3")
    axes[0].set_title("(a) all cases")
    axes[1].set_title("(b) the cluster, DTE < 30 µm")
    handles = [plt.Line2D([], [], ls="", marker="o", color=CASE_COLOR.get(c, GEARSIM), ms=5, label=name)
               for c, name, *_ in pts]
    handles += [plt.Line2D([], [], ls="", marker="o", color="0.3", ms=5, label="gearsim (filled)")]
    if paper:
        handles += [plt.Line2D([], [], ls="-", lw=0.6, marker="s", mfc="w", mec="0.3", color="0.3", ms=5,
                               label="paper's Table 2 (open), joined")]
    legend_below(fig, handles, ncol=2)
    out.save(fig, "fig08_metric_map",
             "The ablation cases" + (" and the CF-ILC trade-off trial" if cmp else "")
             + " on the plane of DTE and mesh-force AC RMS: gearsim (filled circle) joined to the paper's value "
             "of the same case (open square, one colour per case); (b) magnifies the dashed box of (a). "
             "Cases whose points coincide within 0.4 % share one entry.")


def draw(folder, out, paper, found):
    cmp = found.get("compare")
    if not cmp:
        say("fig07_ablation, fig08_metric_map: no compare folder given, so without the controllers' rows")
    fig7_ablation(folder.summary, out, paper, cmp)
    fig8_map(folder.summary, out, paper, cmp)
