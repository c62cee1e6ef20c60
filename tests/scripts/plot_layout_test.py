#!/usr/bin/env python3
"""Every figure of gearsim.plot, drawn from short outputs of every command, checked from
matplotlib's own text extents: no two visible texts overlap (tick labels, axis labels, titles,
annotations, legend boxes, colour-bar labels), no annotation or legend leaves its axes (a figure
legend: the figure), no legend covers data, no annotation covers a marker or a line, and every
text is at least 6 pt once the figure is printed at column width (85 mm).

    plot_layout_test.py GEARSIM SRC [--old PLOT_PY] [--data DIR]

--old runs the same checks on an older single-file scripts/plot.py (its figures are caught as
they are saved); --data reuses the command outputs of an earlier run's folder."""

import argparse
import importlib.util
import os
import shutil
import sys
import tempfile
import types

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_outputs  # noqa: E402

COLUMN_IN = 85.0 / 25.4
MIN_PT = 6.0
TOL = 0.5  # px: boxes that merely touch do not overlap

failures = []
checked = []


# ---------------------------------------------------------------- what is drawn

def all_axes(fig):
    out = []

    def walk(ax):
        if ax.get_visible():
            out.append(ax)
            for c in ax.child_axes:
                walk(c)

    for ax in fig.axes:
        walk(ax)
    return out


def panel(ax):
    t = ax.get_title() or ax.get_title(loc="left") or ax.get_ylabel() or ax.get_xlabel()
    return f"axes '{t[:40]}'" if t else "an untitled axes"


def tick_labels(axis):
    try:
        ticks = axis._update_ticks()  # the ticks a draw shows: those within the view limits
    except AttributeError:
        ticks = axis.get_major_ticks() + axis.get_minor_ticks()
    out = []
    for t in ticks:
        for lab in (t.label1, t.label2):
            if t.get_visible() and lab.get_visible() and lab.get_text().strip():
                out.append(lab)
    return out


def texts(fig):
    """(text artist, kind, owning axes or None) for every visible text; a legend as one box."""
    items = []
    for ax in all_axes(fig):
        for axis in (ax.xaxis, ax.yaxis):
            if ax.axison and axis.get_visible():
                items += [(t, "tick label", ax) for t in tick_labels(axis)]
                items += [(axis.label, "axis label", ax), (axis.get_offset_text(), "offset text", ax)]
        for loc in ("center", "left", "right"):
            items.append((getattr(ax, {"center": "title", "left": "_left_title", "right": "_right_title"}[loc]),
                          "title", ax))
        items += [(t, "annotation", ax) for t in ax.texts]
        if ax.get_legend() is not None:
            items.append((ax.get_legend(), "legend", ax))
    items += [(t, "figure text", None) for t in fig.texts if t is not fig._suptitle]
    if fig._suptitle is not None:
        items.append((fig._suptitle, "suptitle", None))
    items += [(lg, "figure legend", None) for lg in fig.legends]
    return [(a, k, ax) for a, k, ax in items if a.get_visible() and (k.endswith("legend") or a.get_text().strip())]


def describe(a, kind):
    return f"{kind} '{a.get_text()[:30]}'" if not kind.endswith("legend") else kind


def overlap(a, b):
    return (min(a.x1, b.x1) - max(a.x0, b.x0) > TOL) and (min(a.y1, b.y1) - max(a.y0, b.y0) > TOL)


def inside(a, b):
    return a.x0 >= b.x0 - 1 and a.x1 <= b.x1 + 1 and a.y0 >= b.y0 - 1 and a.y1 <= b.y1 + 1


def segments_hit(p, box):
    """Whether any segment of the polyline p (display coordinates) passes through box (Liang-Barsky)."""
    if len(p) == 0:
        return False
    if len(p) == 1:
        p = np.vstack([p, p])
    a, b = p[:-1], p[1:]
    ok = np.all(np.isfinite(a), axis=1) & np.all(np.isfinite(b), axis=1)
    a, b = a[ok], b[ok]
    d = b - a
    t0, t1 = np.zeros(len(a)), np.ones(len(a))
    reject = np.zeros(len(a), dtype=bool)
    for pk, qk in ((-d[:, 0], a[:, 0] - box.x0), (d[:, 0], box.x1 - a[:, 0]),
                   (-d[:, 1], a[:, 1] - box.y0), (d[:, 1], box.y1 - a[:, 1])):
        zero = pk == 0
        reject |= zero & (qk < 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(zero, 0.0, qk / np.where(zero, 1.0, pk))
        t0 = np.where(pk < 0, np.maximum(t0, r), t0)
        t1 = np.where(pk > 0, np.minimum(t1, r), t1)
    return bool(np.any(~reject & (t0 <= t1)))


def shrunk(bb):
    from matplotlib.transforms import Bbox
    return Bbox.from_extents(bb.x0 + TOL, bb.y0 + TOL, bb.x1 - TOL, bb.y1 - TOL)


def covers(ax, box, r, patches=True, text=None):
    """What of ax's data the box covers: a line, a marker, a bar or span, a collection."""
    from matplotlib.collections import PathCollection, QuadMesh
    from matplotlib.transforms import Bbox
    frame = ax.get_window_extent(r)
    # the data is clipped to its axes: only the part of the box over the axes can cover it
    if not overlap(box, frame):
        return None
    box = shrunk(Bbox.intersection(box, frame))
    for ln in ax.lines:
        if not ln.get_visible() or ln.get_gid() == "layout-exempt":
            continue
        xy = ln.get_transform().transform(np.column_stack(ln.get_data(orig=False)).astype(float))
        if ln.get_linestyle() not in ("None", "", " ", "none") and segments_hit(xy, box):
            return f"line '{ln.get_label()[:30]}'"
        if ln.get_marker() not in (None, "None", "", " ", "none"):
            h = 0.5 * ln.get_markersize() * ax.figure.dpi / 72.0
            near = (np.abs(xy[:, 0] - np.clip(xy[:, 0], box.x0, box.x1)) < h) & \
                   (np.abs(xy[:, 1] - np.clip(xy[:, 1], box.y0, box.y1)) < h)
            inframe = (xy[:, 0] >= frame.x0) & (xy[:, 0] <= frame.x1) & (xy[:, 1] >= frame.y0) & (xy[:, 1] <= frame.y1)
            if np.any(near & inframe):
                return f"marker of '{ln.get_label()[:30]}'"
    for c in ax.collections:
        if not c.get_visible():
            continue
        if isinstance(c, QuadMesh):
            if patches and overlap(c.get_window_extent(r), box):
                return "the colour map"
        elif isinstance(c, PathCollection):
            off = c.get_offset_transform().transform(c.get_offsets())
            if len(off) and np.any((off[:, 0] > box.x0) & (off[:, 0] < box.x1) & (off[:, 1] > box.y0) &
                                   (off[:, 1] < box.y1)):
                return "a scatter point"
        elif patches or type(c).__name__ == "LineCollection":
            tr = c.get_transform()
            for path in c.get_paths():
                if segments_hit(tr.transform(path.vertices), box):
                    return f"a {type(c).__name__}"
    if patches:
        for p in ax.patches:
            if not p.get_visible() or p is getattr(text, "arrow_patch", None):
                continue
            bb = p.get_window_extent(r)
            if bb.width > TOL and bb.height > TOL and overlap(bb, box):
                return "a bar or span"
    return None


# ---------------------------------------------------------------- the checks

def check_figure(name, fig):
    from matplotlib.text import Text
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    checked.append(name)
    found = []
    width = fig.get_figwidth()
    items = texts(fig)
    # an annotation's own box, without its leader line
    boxes = [(a, k, ax, Text.get_window_extent(a, r) if isinstance(a, Text) else a.get_window_extent(r))
             for a, k, ax in items]
    fbox = fig.bbox
    for a, k, ax, bb in boxes:
        if not k.endswith("legend"):
            size = a.get_fontsize() * COLUMN_IN / width
            if size < MIN_PT - 0.05:
                found.append(f"{describe(a, k)} is {size:.1f} pt at column width ({a.get_fontsize():.1f} pt on a "
                             f"{width:.1f} in figure)")
        if not inside(bb, fbox):
            found.append(f"{describe(a, k)} leaves the figure")
        if k in ("annotation", "legend") and ax is not None and not inside(bb, ax.get_window_extent(r)):
            found.append(f"{describe(a, k)} leaves its {panel(ax)}")
        if k in ("legend", "figure legend"):
            for data_ax in ([ax] if ax is not None else all_axes(fig)):
                what = covers(data_ax, bb, r)
                if what:
                    found.append(f"{describe(a, k)} of {panel(ax) if ax else 'the figure'} covers {what}"
                                 + ("" if ax else f" in {panel(data_ax)}"))
        if k == "annotation":
            what = covers(ax, bb, r, patches=False, text=a)
            if what:
                found.append(f"{describe(a, k)} in {panel(ax)} covers {what}")
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            a, ka, axa, ba = boxes[i]
            b, kb, axb, bb = boxes[j]
            if overlap(ba, bb):
                where = panel(axa) if axa is not None else "the figure"
                found.append(f"{describe(a, ka)} overlaps {describe(b, kb)} ({where})")
    for f in found:
        failures.append(f"{name}: {f}")


# ---------------------------------------------------------------- drawing

def load_package(src):
    """gearsim.plot from the source tree, without gearsim/__init__.py (which needs the compiled core)."""
    if "gearsim" not in sys.modules:
        pkg = types.ModuleType("gearsim")
        pkg.__path__ = [os.path.join(src, "python", "gearsim")]
        sys.modules["gearsim"] = pkg
    import gearsim.plot
    return gearsim.plot


def draw_new(src, dirs, out):
    plot = load_package(src)
    plot.render([dirs[k] for k in ("run", "norollback", "ablate", "compare", "perturb", "frf", "map", "cal")],
                out, report=True, on_figure=check_figure)
    if "multichannel" in dirs:
        plot.render([dirs["multichannel"]], os.path.join(out, "multichannel"), on_figure=check_figure)
    if "planetary" in dirs:
        plot.render([dirs["planetary"]], os.path.join(out, "planetary"), on_figure=check_figure)


def draw_old(src, old, dirs, out, w):
    """An old single-file plot.py: each figure checked when it is first saved."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    # its paper figures are found relative to itself: beside a data/ of the source tree
    os.makedirs(os.path.join(w, "old", "scripts"), exist_ok=True)
    shutil.copy(old, os.path.join(w, "old", "scripts", "plot.py"))
    if not os.path.exists(os.path.join(w, "old", "data")):
        os.symlink(os.path.join(src, "data"), os.path.join(w, "old", "data"))
    seen = set()
    save = Figure.savefig

    def savefig(fig, fname, *a, **kw):
        if id(fig) not in seen:
            seen.add(id(fig))
            check_figure(os.path.splitext(os.path.basename(str(fname)))[0], fig)
        return save(fig, fname, *a, **kw)

    Figure.savefig = savefig
    spec = importlib.util.spec_from_file_location("plot_old", os.path.join(w, "old", "scripts", "plot.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for group in (("run", "norollback", "ablate", "compare", "perturb", "frf", "cal"), ("map",)):
        mod.main([dirs[k] for k in group] + ["--out", out, "--report"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("gearsim")
    ap.add_argument("src")
    ap.add_argument("--old", help="an older single-file scripts/plot.py to check instead")
    ap.add_argument("--data", help="a folder holding the command outputs already (from --keep)")
    ap.add_argument("--keep", help="make the command outputs in this folder and keep them")
    a = ap.parse_args()
    ok = []
    with tempfile.TemporaryDirectory() as w:
        base = a.data or a.keep or w
        if a.data:
            dirs = {k: os.path.join(base, k) for k in ("run", "norollback", "ablate", "compare", "perturb", "frf",
                                                       "map", "cal", "multichannel", "planetary")
                    if k not in ("multichannel", "planetary") or os.path.isdir(os.path.join(base, k))}
        else:
            os.makedirs(base, exist_ok=True)
            dirs = plot_outputs.make(a.gearsim, a.src, base, lambda n, v: ok.append((n, v)), cases=8, case_trials=3)
        for n, v in ok:
            if not v:
                failures.append(f"command failed: {n}")
        out = os.path.join(w, "fig")
        if a.old:
            draw_old(a.src, a.old, dirs, out, w)
        else:
            draw_new(a.src, dirs, out)
    expected = {"fig02_task", "fig03_improvement", "fig04_cost", "fig05_overlay", "fig06_input", "fig07_ablation",
                "fig08_metric_map", "fig09_compare", "fig10_distributions", "fig11_paired", "fig12_selected_trials",
                "fig13_order_spectrum", "fig14_campbell", "fig15_frequency_response", "fig16_sweep_map",
                "fig17_sensitivity", "fig18_calibration"}
    if not a.old and "multichannel" in dirs:  # figures of several channels (not in older plot.py files)
        expected |= {"fig_channel_learning", "fig_channel_inputs", "fig_gain_matrix"}
    if not a.old and "planetary" in dirs:  # a planetary set's figure
        expected |= {"fig_planet_forces"}
    missing = expected - set(checked)
    if missing:
        failures.append("not drawn: " + ", ".join(sorted(missing)))
    for f in failures:
        print("FAIL:", f)
    print(f"plot layout: {len(checked)} figures checked, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
