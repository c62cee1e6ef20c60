"""What every figure family shares: the dependencies, the output folders' files, the paper's
figures, the figure sizes and styles, saving, and a label placer."""

import csv
import json
import os
import sys

import numpy as np

PROG = "gearsim-plot"
INSTALL_HINT = "python3 -m pip install 'gearsim[plot]' (or python3 -m pip install {what})"


class MissingDependency(Exception):
    """A package the plotting needs is not installed: the one-line message says which and how."""

    def __init__(self, what, why):
        super().__init__(f"{PROG}: {what} is not installed ({why}); install it with "
                         + INSTALL_HINT.format(what=what))


def say(msg):
    """A note on stderr: what was skipped or left out, and why."""
    print(f"{PROG}: {msg}", file=sys.stderr)


def pyplot():
    """matplotlib's pyplot on the Agg backend, imported on first use."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingDependency("matplotlib", "needed to draw the figures") from None
    return plt


def h5py_or_none():
    try:
        import h5py
    except ImportError:
        return None
    return h5py


# ---------------------------------------------------------------- the paper's figures

def find_reference(explicit=None):
    """data/reference.json: the --reference file, the copy installed beside the package, or the
    source tree's (any folder above this module holding data/reference.json)."""
    if explicit:
        return explicit
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.path.join(os.path.dirname(here), "data", "reference.json")]
    d = here
    while True:
        candidates.append(os.path.join(d, "data", "reference.json"))
        up = os.path.dirname(d)
        if up == d:
            break
        d = up
    for c in candidates:
        if os.path.isfile(c):
            return c
    return None


def load_paper(path):
    """The paper's tables and section 3.5/3.6 figures, keyed as the figures and the report use them."""
    with open(path) as f:
        ref = json.load(f)["paper"]

    def row(m):
        return (m["dte_ac_rms_um"], m["mesh_force_ac_rms_kN"], m["contact_loss_pct"], m["reengagements"])

    def short(m):
        return {"dte": m["dte_ac_rms_um"], "force": m["mesh_force_ac_rms_kN"], "loss": m["contact_loss_pct"],
                "reeng": m["reengagements"], **({"trial": m["trial"]} if "trial" in m else {})}

    t1, t2, s35, s36 = ref["table1"], ref["table2"], ref["section_3_5"], ref["section_3_6"]
    dte, force = s36["dte_suppression_pct"], s36["force_suppression_pct"]
    return {
        "table1": {"baseline": short(t1["baseline"]), "tradeoff": short(t1["tradeoff"]),
                   "dte_reduction": t1["dte_reduction_pct"], "force_reduction": t1["force_reduction_pct"],
                   "rejected_trials": t1.get("rejected_trials")},
        "table2": {k: row(v) for k, v in t2.items() if k not in ("pid", "cf_ilc")},
        "pid": row(t2["pid"]),
        "cf_ilc_table2": row(t2["cf_ilc"]),
        "norollback_terminal": row(s35["norollback_terminal"]),
        "cfilc_terminal": row(s35["cfilc_terminal"]),
        "perturb": {"dte_mean": dte["mean"], "dte_median": dte["median"], "dte_q1": dte["q1"], "dte_q3": dte["q3"],
                    "force_mean": force["mean"], "force_median": force["median"], "force_q1": force["q1"],
                    "force_q3": force["q3"], "both_positive": s36["both_positive"],
                    "dte_nonnegative": s36["dte_nonnegative"], "force_nonnegative": s36["force_nonnegative"],
                    "loss_median": s36["selected_contact_loss_pct_median"],
                    "reeng_median": s36["selected_reengagements_median"],
                    "unsafe_executed": s36["unsafe_executed"], "unsafe_retained": s36["unsafe_retained"],
                    "norollback_unsafe_executed": s36["norollback_unsafe_executed"],
                    "fallback": s36["fallback_to_baseline"]},
        "histogram": s36["selected_trial_histogram"],
    }


# ---------------------------------------------------------------- the output folders

def load_summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def kind_of(summary):
    cmd = summary.get("command", "")
    if cmd.startswith("run"):
        return "norollback" if ("no-rollback" in cmd or summary.get("rollback") is False) else "run"
    return cmd


def read_csv_rows(path):
    """The rows of a cases.csv or sweep.csv that did not fail."""
    with open(path) as f:
        return [r for r in csv.DictReader(f) if not r["failure"]]


class Traces:
    """Trace groups of a run or compare folder, from trace.h5 or the CSV files."""

    COLUMNS = {"t": "t_s", "x_rel": "x_rel_m", "F_mesh": "F_mesh_N", "F_c": "F_c_N", "omega_avg": "omega_avg_rad_per_s",
               "I_c": "I_c", "a_ctrl": "a_ctrl_rad_per_s2"}

    def __init__(self, d):
        self.dir = d
        self.h5 = os.path.join(d, "trace.h5")
        self.u_exec = None
        self.groups = {}
        self.order_spectra = {}
        self.meshes = {}  # a drivetrain's trace.h5: group -> mesh name -> x_rel, F_mesh, I_c
        self.channels = {}  # several channels: actuator -> u_exec (trial x t, its unit)
        self.bodies = {}  # a drivetrain's trace.h5: group -> body name -> theta
        if os.path.exists(self.h5):
            h5py = h5py_or_none()
            if h5py is None:
                raise MissingDependency("h5py", "needed to read " + self.h5)
            with h5py.File(self.h5, "r") as f:
                for name, g in f.items():
                    if isinstance(g, h5py.Group) and name != "u_exec":
                        self.groups[name] = {k: np.asarray(g[k]) for k in self.COLUMNS if k in g}
                        if "meshes" in g:
                            self.meshes[name] = {m: {k: np.asarray(g["meshes"][m][k]) for k in ("x_rel", "F_mesh", "I_c")}
                                                 for m in g["meshes"]}
                        if "bodies" in g:  # a drivetrain's body angles (the carrier's, for a revolution)
                            self.bodies[name] = {b: {"theta": np.asarray(g["bodies"][b]["theta"])}
                                                 for b in g["bodies"] if "theta" in g["bodies"][b]}
                        if "order_spectrum" in g:
                            s = g["order_spectrum"]
                            self.order_spectra[name] = (np.asarray(s["order"]), np.asarray(s["dte"]),
                                                        np.asarray(s["mesh_force"]))
                if "u_exec" in f and isinstance(f["u_exec"], h5py.Group):
                    # several channels: u_exec/<actuator>; the first one stands for u_exec
                    self.channels = {a: np.asarray(f["u_exec"][a]) for a in f["u_exec"]}
                    self.u_exec = next(iter(self.channels.values())) if self.channels else None
                elif "u_exec" in f:
                    self.u_exec = np.asarray(f["u_exec"])
        else:
            for fn in sorted(os.listdir(d)):
                if (fn.endswith(".csv") and not fn.endswith("_events.csv") and fn not in ("u_exec.csv", "cases.csv")
                        and not fn.startswith("u_exec_")):
                    data = np.genfromtxt(os.path.join(d, fn), delimiter=",", names=True)
                    self.groups[fn[:-4]] = {k: np.asarray(data[c]) for k, c in self.COLUMNS.items()
                                            if c in data.dtype.names}
            u = os.path.join(d, "u_exec.csv")
            if os.path.exists(u):
                self.u_exec = np.genfromtxt(u, delimiter=",", skip_header=1)[:, 1:].T
            for fn in sorted(os.listdir(d)):
                if fn.startswith("u_exec_") and fn.endswith(".csv"):
                    rows = np.genfromtxt(os.path.join(d, fn), delimiter=",", skip_header=1)
                    self.channels[fn[len("u_exec_"):-4]] = np.atleast_2d(rows)[:, 1:].T

    def rate(self):
        """The sampling rate, from the time grid."""
        t = self.groups["baseline"]["t"]
        return 1.0 / (t[1] - t[0]) if len(t) > 1 else 10000.0


def setup_of(summary):
    """The task profile and the windows a run used (summaries before 0.2.0: the paper's)."""
    s = summary.get("setup", {})
    w = s.get("windows", {})
    return (s.get("task_profile", "three_stage"), w.get("mid_start_s", 0.40), w.get("mid_end_s", 0.60),
            w.get("steady_start_s", 1.0))


def window_mask(t, a, b):
    return (t >= a - 1e-9) & (t <= b + 1e-9)


UNITS = (("_N_s_per_rad", "N s/rad"), ("_N_s_per_m", "N s/m"), ("_N_per_m", "N/m"), ("_rad_per_s2", "rad/s²"),
         ("_rad_per_s", "rad/s"), ("_kg_m2", "kg m²"), ("_rpm", "rpm"), ("_um", "µm"), ("_mm", "mm"),
         ("_deg", "deg"), ("_rad", "rad"), ("_Hz", "Hz"), ("_kN", "kN"), ("_N", "N"), ("_s", "s"))


def key_label(key):
    """A config key as an axis label: its full name, its unit in brackets."""
    for suffix, unit in UNITS:
        if key.endswith(suffix):
            return f"{key} [{unit}]"
    return f"{key} [-]"


# ---------------------------------------------------------------- sizes, styles, saving

COLUMN_IN = 85.0 / 25.4  # a journal column
MIN_PT = 6.3  # the smallest text, printed at column width

GEARSIM = "0.3"  # gearsim's uncontrolled rows
PAPER_FILL = "0.82"  # the paper's published values
PAPER_EDGE = "0.45"
VIBRO = "tab:orange"  # a vibro-impact row: only the regime is meaningful
CTRL_ORDER = ["no_control", "pid", "incremental_pid", "cf_ilc"]
CTRL_COLOR = {"no_control": GEARSIM, "pid": "tab:purple", "incremental_pid": "tab:green", "cf_ilc": "tab:blue"}
CTRL_LABEL = {"no_control": "no control", "pid": "traditional PID", "incremental_pid": "incremental PID",
              "cf_ilc": "CF-ILC"}
BASELINE = "0.55"  # a baseline trace under a controlled one


def base_pt(width_in):
    """The font size of a figure width_in wide: MIN_PT once it is shrunk to a column."""
    return max(7.0, MIN_PT * width_in / COLUMN_IN)


def new_figure(width_in, height_in, nrows=1, ncols=1, **kw):
    """A figure drawn for its printed width, every text at one size that stays legible at a column."""
    plt = pyplot()
    pt = base_pt(width_in)
    plt.rcParams.update({"font.size": pt, "axes.titlesize": pt, "axes.labelsize": pt, "xtick.labelsize": pt,
                         "ytick.labelsize": pt, "legend.fontsize": pt, "legend.title_fontsize": pt,
                         "figure.titlesize": pt * 1.1, "axes.grid": True, "grid.alpha": 0.3,
                         "grid.linewidth": 0.5, "lines.linewidth": 1.0, "lines.markersize": 4.5,
                         "axes.linewidth": 0.6, "xtick.major.width": 0.6, "ytick.major.width": 0.6,
                         "legend.frameon": False, "legend.borderaxespad": 0.3, "legend.handlelength": 1.6,
                         "axes.titlepad": 4.0, "savefig.dpi": 300, "figure.dpi": 100,
                         "axes.formatter.useoffset": False, "axes.formatter.limits": (-4, 5),
                         "mathtext.default": "regular"})
    fig, axes = plt.subplots(nrows, ncols, figsize=(width_in, height_in), layout="constrained", **kw)
    fig.get_layout_engine().set(h_pad=0.03, w_pad=0.03, hspace=0.04, wspace=0.04)
    return fig, axes


def legend_below(fig, handles, labels=None, ncol=2):
    """A figure legend under the panels, out of the data's way."""
    if labels is None:
        labels = [h.get_label() for h in handles]
    return fig.legend(handles, labels, loc="outside lower center", ncol=ncol, columnspacing=1.2,
                      handletextpad=0.5)


class Output:
    """The figures' folder: saves each figure (PNG and PDF), keeps its caption, lets a hook see the
    finished figure first, and says what it skipped."""

    def __init__(self, out, on_figure=None):
        self.out = out
        self.on_figure = on_figure
        self.written = []
        self.captions = {}
        self.figures = []

    def save(self, fig, name, caption):
        plt = pyplot()
        fig.canvas.draw()  # the layout, as saved
        if self.on_figure:
            self.on_figure(name, fig)
        for ext in ("png", "pdf"):
            path = os.path.join(self.out, f"{name}.{ext}")
            fig.savefig(path)
            self.written.append(path)
        self.captions[name] = caption
        self.figures.append(name)
        plt.close(fig)

    def skip(self, name, why):
        say(f"{name}: not drawn: {why}")


# ---------------------------------------------------------------- labels beside points

def _overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def place_labels(ax, xs, ys, labels, markers=(), color="k", pad=1.5):
    """Label points without covering another label, a marker (markers: (xs, ys, size in pt) each)
    or the axes' edge: each label tries positions around its point, nearest first, then further
    out with a leader line. Call it last: it places in the figure's final layout."""
    from matplotlib.transforms import Bbox
    fig = ax.figure
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    obstacles = [b for mx, my, size in markers for b in marker_boxes(ax, mx, my, size)]
    frame = ax.get_window_extent(r)
    pts = ax.transData.transform(np.column_stack([xs, ys]))
    px = fig.dpi / 72.0
    blocked = obstacles
    directions = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]
    placed = []
    for (x, y), label in zip(pts, labels):
        best = None
        for radius in (5, 9, 14, 20):
            for dx, dy in directions:
                ha = "left" if dx > 0 else "right" if dx < 0 else "center"
                va = "bottom" if dy > 0 else "top" if dy < 0 else "center"
                off = (dx * radius / (1.41 if dx and dy else 1), dy * radius / (1.41 if dx and dy else 1))
                t = ax.annotate(label, (x, y), xycoords="figure pixels", xytext=off, textcoords="offset points",
                                ha=ha, va=va, color=color, annotation_clip=False)
                t.set_in_layout(False)
                bb = t.get_window_extent(r).expanded(1.0, 1.0)
                bb = Bbox.from_extents(bb.x0 - pad * px, bb.y0 - pad * px, bb.x1 + pad * px, bb.y1 + pad * px)
                inside = bb.x0 >= frame.x0 and bb.x1 <= frame.x1 and bb.y0 >= frame.y0 and bb.y1 <= frame.y1
                hits = sum(_overlap(bb, o) for o in blocked + placed)
                score = (0 if inside else 1, hits, radius)
                if best is None or score < best[0]:
                    if best is not None:
                        best[1].remove()
                    best = (score, t, bb, off)
                else:
                    t.remove()
                if score[:2] == (0, 0):
                    break
            if best[0][:2] == (0, 0):
                break
        score, t, bb, off = best
        # data coordinates, so the label follows its point when the layout settles; a far one
        # gets a leader line to its point
        xy = ax.transData.inverted().transform((x, y))
        far = abs(off[0]) + abs(off[1]) > 12
        t.remove()
        t = ax.annotate(label, xy, xytext=off, textcoords="offset points", ha=t.get_ha(), va=t.get_va(),
                        color=color, annotation_clip=False,
                        arrowprops={"arrowstyle": "-", "lw": 0.5, "color": "0.4", "shrinkA": 1, "shrinkB": 3}
                        if far else None)
        t.set_in_layout(False)
        placed.append(bb)
    return placed


def marker_boxes(ax, xs, ys, size_pt):
    """The pixel boxes of markers size_pt across at the given points, as obstacles for labels."""
    from matplotlib.transforms import Bbox
    pts = ax.transData.transform(np.column_stack([xs, ys]))
    h = 0.5 * size_pt * ax.figure.dpi / 72.0
    return [Bbox.from_extents(x - h, y - h, x + h, y + h) for x, y in pts]
