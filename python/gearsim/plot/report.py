"""report.md: the paper's Table 1, Table 2 and the section 3.5 and 3.6 figures beside ours, with
the differences, the figures embedded with their captions."""

import os

import numpy as np

from .ablate import ABL_ORDER
from .common import CTRL_ORDER
from .perturb import factor_name, sensitivity_order

# the paper's published precision per metric: DTE, force, loss, re-engagements
ND = (2, 3, 2, 0)


def fmt(v, nd):
    """A number with nd decimals; a value that rounds to zero is 0, never -0."""
    t = f"{v:.{nd}f}"
    return t[1:] if t.startswith("-") and float(t) == 0 else t


def fmt_diff(v, nd):
    """A signed difference (ours - paper), with the same zero rule."""
    t = fmt(v, nd)
    return t if t.startswith("-") or float(t) == 0 else "+" + t


def figures(out, *names):
    """The written figures among names (and their per-folder variants), each with its caption."""
    lines = []
    for name in out.figures:
        if any(name == n or name.startswith(n + "_") for n in names):
            number = int(name[3:5])
            lines += [f"![Figure {number}]({name}.png)", "", f"*Figure {number}.* {out.captions[name]}", ""]
    return lines


def table1(run, paper, out):
    b = run["trials"][0]
    sel = run["selected"]["tradeoff"]["trial"]
    t = run["trials"][sel] if sel > 0 else b
    p1 = paper["table1"]
    L = ["## Table 1: baseline and trade-off CF-ILC", "",
         "| metric | paper baseline | ours | paper trade-off | ours | difference (trade-off) |",
         "|---|---|---|---|---|---|"]
    rows = [("DTE AC RMS (µm)", "dte", "dte_ac_rms_um", 2), ("Mesh-force AC RMS (kN)", "force", "mesh_force_ac_rms_kN", 3),
            ("Contact-loss rate (%)", "loss", "contact_loss_pct", 2), ("Re-engagements", "reeng", "reengagements", 0)]
    for name, pk, ok, nd in rows:
        pb, pt = p1["baseline"][pk], p1["tradeoff"][pk]
        L.append(f"| {name} | {fmt(pb, nd)} | {fmt(b[ok], nd)} | {fmt(pt, nd)} | {fmt(t[ok], nd)} | "
                 f"{fmt_diff(t[ok] - pt, nd)} |")
    rd = -t.get("I_dte_rms_pct", 0.0) if sel > 0 else 0.0
    rf = -t.get("I_mesh_force_rms_pct", 0.0) if sel > 0 else 0.0
    L += [f"| DTE AC RMS change (%) | | | {fmt(-p1['dte_reduction'], 2)} | {fmt(rd, 2)} | "
          f"{fmt_diff(rd + p1['dte_reduction'], 2)} |",
          f"| Mesh-force AC RMS change (%) | | | {fmt(-p1['force_reduction'], 2)} | {fmt(rf, 2)} | "
          f"{fmt_diff(rf + p1['force_reduction'], 2)} |",
          f"| Representative trial | | | {p1['tradeoff']['trial']} | {sel} | |", ""]
    L += [f"The paper's Table 1 baseline ({fmt(p1['baseline']['dte'], 2)} µm, {fmt(p1['baseline']['force'], 3)} kN) "
          f"and its Table 2 full-model row ({fmt(paper['table2']['full'][0], 2)} µm, "
          f"{fmt(paper['table2']['full'][1], 3)} kN) are the same uncontrolled nominal case, yet differ; both are "
          "quoted as published. gearsim has one baseline: its Table 1 baseline and its Table 2 full row are equal.", ""]
    why = []
    for r_ in run["rejected"]:
        tr_ = run["trials"][r_]
        why.append(f"trial {r_} ({', '.join(tr_.get('failed_limits', [])) or 'a limit'})")
    prej = p1.get("rejected_trials")
    L += ["Rejected trials: " + (", ".join(why) or "none")
          + f"; unsafe candidates retained: {run['audit']['unsafe_retained']}.", ""]
    if prej is not None and prej != len(run["rejected"]):
        pb = p1["baseline"]
        dd = 100.0 * (b["dte_ac_rms_um"] / pb["dte"] - 1.0)
        df = 100.0 * (b["mesh_force_ac_rms_kN"] / pb["force"] - 1.0)
        dl = b["contact_loss_pct"] - pb["loss"]
        L += [f"The paper rejects {prej} candidates in its ten trials, this run {len(run['rejected'])}. The acceptance "
              "limits test each trial's contact loss, re-engagements and peak force against the last accepted "
              "trial's, so which candidates fail follows the plant they run on: the calibrated gear's baseline "
              f"differs from the paper's by {fmt_diff(dd, 1)} % in DTE, {fmt_diff(df, 1)} % in mesh force and "
              f"{fmt_diff(dl, 2)} pp in contact loss (Table 1 above), and its learning trajectory crosses the limits "
              "at other trials. The learner, its gains and its limits are the paper's (docs/model.md); the "
              "difference is the calibration's.", ""]
    term = run.get("terminal")
    if term:
        L += terminal_table("CF-ILC terminal state (the last kept trial)", paper["cfilc_terminal"], term)
        L += [f"| Trial | - | {term['trial']} | |", ""]
    return L + figures(out, "fig02_task", "fig03_improvement", "fig04_cost", "fig05_overlay", "fig06_input")


def terminal_table(title, pc, term):
    return [f"| {title} | paper | ours | difference |", "|---|---|---|---|",
            f"| DTE AC RMS (µm) | {pc[0]:.3f} | {term['dte_ac_rms_um']:.3f} | "
            f"{fmt_diff(term['dte_ac_rms_um'] - pc[0], 3)} |",
            f"| Mesh-force AC RMS (kN) | {pc[1]:.3f} | {term['mesh_force_ac_rms_kN']:.3f} | "
            f"{fmt_diff(term['mesh_force_ac_rms_kN'] - pc[1], 3)} |",
            f"| Contact-loss rate (%) | {pc[2]:.3f} | {term['contact_loss_pct']:.3f} | "
            f"{fmt_diff(term['contact_loss_pct'] - pc[2], 3)} |",
            f"| Re-engagements | {pc[3]} | {term['reengagements']} | {term['reengagements'] - pc[3]:+d} |"]


def table2(abl, paper, out):
    L = ["## Table 2: ablations", "",
         "| case | DTE µm paper | ours | diff | F kN paper | ours | diff | loss % paper | ours | diff | "
         "re-eng. paper | ours | diff | converged |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    keys = ("dte_ac_rms_um", "mesh_force_ac_rms_kN", "contact_loss_pct", "reengagements")
    for c in ABL_ORDER:
        o = abl["cases"][c]
        p = paper["table2"][c]
        conv = "not checked"
        if "check" in o:
            conv = "yes" if o["check"]["all_converged"] else "no (regime only)"
        cells = []
        for k, pv, nd in zip(keys, p, ND):
            cells += [fmt(pv, nd), fmt(o[k], nd), fmt_diff(o[k] - pv, nd)]
        L.append(f"| {o['label']} | " + " | ".join(cells) + f" | {conv} |")
    full = paper["table2"]["full"]
    base = paper["table1"]["baseline"]
    L += ["", f"The paper's full-model row ({fmt(full[0], 2)} µm, {fmt(full[1], 3)} kN, {fmt(full[2], 2)} %, "
              f"{full[3]}) is the uncontrolled nominal case of its Table 1 too, where it reads {fmt(base['dte'], 2)} µm, "
              f"{fmt(base['force'], 3)} kN, {fmt(base['loss'], 2)} %, {base['reeng']}: the paper's two tables "
              "disagree, and each is compared with as published.", ""]
    return L + figures(out, "fig07_ablation", "fig08_metric_map")


def section35(cmp, nr, paper, out):
    L = ["## Section 3.5: actuation channels and the no-rollback comparator", ""]
    if cmp:
        c = cmp["controllers"]
        L += ["| controller | DTE µm | F kN | loss % | re-eng. | DTE supp. % | F supp. % | peak / bound | "
              "paper (DTE / F / loss / re-eng.) |", "|---|---|---|---|---|---|---|---|---|"]
        paper_row = {"pid": paper["pid"], "cf_ilc": paper["cf_ilc_table2"]}
        for k in CTRL_ORDER:
            o = c[k]
            peak = o.get("peak_accel_over_bound")
            if peak is None:
                peak = o.get("peak_force_over_bound")
            pr = paper_row.get(k)
            published = "-" if pr is None else " / ".join(fmt(v, nd) for v, nd in zip(pr, ND))
            L.append(f"| {o['label']} | {o['dte_ac_rms_um']:.2f} | {o['mesh_force_ac_rms_kN']:.3f} | "
                     f"{o['contact_loss_pct']:.2f} | {o['reengagements']} | {o['dte_suppression_pct']:.2f} | "
                     f"{o['force_suppression_pct']:.2f} | {'-' if peak is None else f'{peak:.3f}'} | {published} |")
        L += [""] + figures(out, "fig09_compare")
    if nr:
        term = nr["terminal"]
        L += terminal_table("no-rollback terminal state", paper["norollback_terminal"], term)
        L += [f"| Unsafe candidates executed / retained | - | {nr['audit']['unsafe_executed']} / "
              f"{nr['audit']['unsafe_retained']} | |", ""]
    return L


def section36(per, paper, out):
    s = per["statistics"]
    pp = paper["perturb"]
    d, f = s["dte_suppression_pct"], s["force_suppression_pct"]
    rows = [("DTE suppression mean (%)", pp["dte_mean"], d["mean"], 2),
            ("DTE suppression median (%)", pp["dte_median"], d["median"], 2),
            ("DTE suppression Q1 (%)", pp["dte_q1"], d["q1"], 2), ("DTE suppression Q3 (%)", pp["dte_q3"], d["q3"], 2),
            ("Mesh-force suppression mean (%)", pp["force_mean"], f["mean"], 2),
            ("Mesh-force suppression median (%)", pp["force_median"], f["median"], 2),
            ("Mesh-force suppression Q1 (%)", pp["force_q1"], f["q1"], 2),
            ("Mesh-force suppression Q3 (%)", pp["force_q3"], f["q3"], 2),
            ("Cases with both positive", pp["both_positive"], s["both_positive"], 0),
            ("Cases with DTE >= 0", pp["dte_nonnegative"], s["dte_nonnegative"], 0),
            ("Cases with force >= 0", pp["force_nonnegative"], s["force_nonnegative"], 0),
            ("Median contact loss, selected (%)", pp["loss_median"], s["selected_contact_loss_pct_median"], 2),
            ("Median re-engagements, selected", pp["reeng_median"], s["selected_reengagements_median"], 1),
            ("Unsafe candidates executed (rollback)", pp["unsafe_executed"], s["audit"]["unsafe_executed"], 0),
            ("Unsafe candidates retained (rollback)", pp["unsafe_retained"], s["audit"]["unsafe_retained"], 0),
            ("Unsafe candidates executed (no rollback)", pp["norollback_unsafe_executed"],
             s["audit"]["norollback_unsafe_executed"], 0),
            ("Cases fallen back to the baseline", pp["fallback"], s["fallback_to_baseline"], 0)]
    shard = per.get("shard") or ""
    whole = per.get("cases_requested", s["cases"])
    L = [f"## Section 3.6: {s['cases']} paired perturbation cases ({s['failed']} failed)", "",
         "The perturbation spreads (the config's `perturb.sigma_*`) are gearsim's own assumptions: the paper does "
         "not publish its spreads, only that damping, load and resistance get wider ones. The rows below compare "
         "two batches drawn with different spreads, not a reproduction of the paper's batch.", ""]
    if shard:
        L += [f"**This folder is shard {shard} of a {whole}-case batch**: its statistics cover its own cases only. "
              "Merge the shards (`gearsim merge`) before comparing with the paper.", ""]
    counts = s["cases"] == 100 and not shard
    if not counts:
        L += [f"The paper's counts are over 100 cases; with {s['cases']} cases here the count rows show ours "
              "scaled to 100 cases beside the paper's (the distribution rows need no scaling).", ""]
    L += ["| statistic | paper | ours | difference |", "|---|---|---|---|"]
    for name, p, o, nd in rows:
        is_count = nd == 0 and "retained" not in name
        if is_count and not counts and s["cases"] > 0:
            scaled = o * 100.0 / s["cases"]
            L.append(f"| {name} (per 100 cases) | {fmt(p, nd)} | {fmt(scaled, 1)} ({o} of {s['cases']}) | "
                     f"{fmt_diff(scaled - p, 1)} |")
        else:
            L.append(f"| {name} | {fmt(p, nd)} | {fmt(o, nd)} | {fmt_diff(o - p, nd)} |")
    return L + [""] + figures(out, "fig10_distributions", "fig11_paired", "fig12_selected_trials")


def sensitivity_section(table, out):
    L = ["## Sensitivity of the suppression to the factor groups", "",
         "Rank correlations over the completed cases of `cases.csv` (Spearman, and partial rank correlation "
         "with the other groups' ranks held fixed; positive: a larger factor, a larger suppression), strongest "
         "first as in Figure 17, each with its bootstrap 95 % interval (1000 resamples of the cases, "
         "numpy default_rng(0)).", "",
         "| factor group | DTE: Spearman | DTE: partial | force: Spearman | force: partial |", "|---|---|---|---|---|"]
    tab = {(f, t): row for f, t, *row in table}

    def corr(v, ci):
        if not np.isfinite(v):
            return "n/a"
        return f"{v:+.3f}" + (f" [{ci[0]:+.2f}, {ci[1]:+.2f}]" if np.isfinite(ci[0]) else "")

    for f in sensitivity_order(table):
        d, fo = tab[(f, "dte_suppression_pct")], tab[(f, "force_suppression_pct")]
        L.append(f"| {factor_name(f)} (`f_{f}`) | {corr(d[0], d[2])} | {corr(d[1], d[3])} | {corr(fo[0], fo[2])} | "
                 f"{corr(fo[1], fo[3])} |")
    if any(not np.isfinite(t[3]) for t in table):
        L += ["", "n/a: a partial rank correlation needs more cases than factor groups + 2; a Spearman "
                  "correlation needs a factor and a suppression that vary."]
    return L + [""] + figures(out, "fig17_sensitivity")


def report(found, out, paper):
    """Writes out/report.md from the first folder of each kind."""
    first = {k: v[0] for k, v in found.items()}
    L = ["# gearsim against the paper", "",
         "Generated by `gearsim-plot --report` (`python3 -m gearsim.plot`) from the output folders: "
         + ", ".join(f"`{f.dir}` ({f.kind})" for v in found.values() for f in v) + ".", ""]
    # where each folder's numbers come from: the version, the build and the config
    L += ["| folder | command | gearsim | git commit | config | config hash |", "|---|---|---|---|---|---|"]
    for v in found.values():
        for fo in v:
            sm = fo.summary
            L.append(f"| `{fo.dir}` | {sm.get('command', fo.kind)} | {sm.get('gearsim_version', '?')} | "
                     f"{sm.get('invocation', {}).get('git_commit', 'not a checkout')[:12]} | "
                     f"`{sm.get('config_source', '?')}` | `{sm.get('config_hash', '?')}` |")
    L += ["", "Every *difference* below is ours minus the paper's; the paper's values are printed with their "
              "published precision.", ""]
    if "run" in first:
        L += table1(first["run"].summary, paper, out)
    if "ablate" in first:
        L += table2(first["ablate"].summary, paper, out)
    cmp, nr = first.get("compare"), first.get("norollback")
    if cmp or nr:
        L += section35(cmp.summary if cmp else None, nr.summary if nr else None, paper, out)
    if "perturb" in first:
        L += section36(first["perturb"].summary, paper, out)
        if getattr(first["perturb"], "sensitivity", None):
            L += sensitivity_section(first["perturb"].sensitivity, out)
    rest = figures(out, "fig13_order_spectrum", "fig14_campbell", "fig15_frequency_response", "fig16_sweep_map",
                   "fig18_calibration")
    if rest:
        L += ["## Spectra, sweeps and calibration", ""] + rest
    path = os.path.join(out.out, "report.md")
    with open(path, "w") as fh:
        fh.write("\n".join(L) + "\n")
    out.written.append(path)
