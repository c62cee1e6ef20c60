"""The command line: recognise each folder, draw every family's figures, write the report."""

import argparse
import os
import sys

class FolderError(Exception):
    """A folder that is not a gearsim output folder."""


class Folder:
    """One output folder: where it is, its summary and its kind."""

    def __init__(self, d, summary, kind):
        self.dir, self.summary, self.kind = d, summary, kind
        self.sensitivity = None


def read_folders(dirs):
    from .common import kind_of, load_summary
    found = {}
    for d in dirs:
        if not os.path.exists(os.path.join(d, "summary.json")):
            if os.path.exists(os.path.join(d, "modes.json")):  # gearsim modes --out
                import json
                with open(os.path.join(d, "modes.json")) as f:
                    s = json.load(f)
                found.setdefault("modes", []).append(Folder(d, s, "modes"))
                continue
            raise FolderError(f"{d}: no summary.json, not a gearsim output folder")
        s = load_summary(d)
        k = kind_of(s)
        found.setdefault(k, []).append(Folder(d, s, k))
    return found


def render(dirs, out, report=False, reference=None, on_figure=None):
    """Draws every folder's figures into out (and report.md): returns the files written."""
    from . import ablate, calibrate, common, compare, modes, perturb, run, sensitivity, sweep
    from .common import MissingDependency, Output, say
    common.pyplot()
    found = read_folders(dirs)
    if "run" in found and common.h5py_or_none() is None:
        for f in found["run"]:
            if os.path.exists(os.path.join(f.dir, "trace.h5")):
                raise MissingDependency("h5py", "needed to read " + os.path.join(f.dir, "trace.h5"))
    ref = common.find_reference(reference)
    paper = common.load_paper(ref) if ref else None
    if paper is None:
        if report:
            raise FolderError("data/reference.json not found (give --reference FILE): report.md compares with "
                              "the paper's figures and needs it")
        say("data/reference.json not found (give --reference FILE): the figures are drawn without the paper's values")
    os.makedirs(out, exist_ok=True)
    o = Output(out, on_figure)
    # folders that would draw the same figures: each figure named by its folder
    def figure_set(f):
        return (f.kind, len(f.summary["sweep"]["axes"])) if f.kind == "sweep" else f.kind

    sets = {}
    for f in (f for v in found.values() for f in v):
        sets.setdefault(figure_set(f), []).append(f)
    for k, v in sets.items():
        if len(v) > 1:
            say(f"{len(v)} {v[0].kind} folders draw the same figures: each is named by its folder (_<folder name>)"
                + ("; report.md uses the first" if report and v[0].kind != "sweep" else ""))

    def each(kind):
        for f in found.get(kind, []):
            same = sets[figure_set(f)]
            yield f, ("_" + os.path.basename(os.path.normpath(f.dir)) if len(same) > 1 else "")

    def suffixed(suffix):
        """An Output view that names every figure with the folder's suffix."""
        if not suffix:
            return o

        class View:
            def save(self, fig, name, caption):
                o.save(fig, name + suffix, caption)

            def skip(self, name, why):
                o.skip(name + suffix, why)

        return View()

    first = {k: v[0].summary for k, v in found.items()}
    for f, sfx in each("run"):
        run.draw(f, suffixed(sfx))
    for f, sfx in each("ablate"):
        ablate.draw(f, suffixed(sfx), paper, first)
    for f, sfx in each("compare"):
        compare.draw(f, suffixed(sfx))
    for f, sfx in each("perturb"):
        perturb.draw(f, suffixed(sfx), paper)
    for f, sfx in each("calibrate"):
        calibrate.draw(f, suffixed(sfx))
    for f, sfx in each("sweep"):
        sweep.draw(f, o, sfx)
    for f, sfx in each("modes"):
        modes.draw(f, suffixed(sfx))
    for f, sfx in each("sensitivity"):
        sensitivity.draw(f, o, sfx)
    for f, _ in each("norollback"):
        say(f"{f.dir} (run --no-rollback): no figure of its own" + ("; report.md gives its terminal state"
                                                                  if report else "; --report gives its terminal state"))
    for kind in set(found) - {"run", "ablate", "compare", "perturb", "calibrate", "sweep", "norollback", "modes",
                              "sensitivity"}:
        for f in found[kind]:
            say(f"{f.dir}: no figures for a '{kind}' folder")
    if report:
        from .report import report as write_report
        write_report(found, o, paper)
    return o.written


def main(argv=None):
    doc = sys.modules[__package__].__doc__
    ap = argparse.ArgumentParser(prog="gearsim-plot", description=doc,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", metavar="DIR",
                    help="gearsim output folders (run, ablate, compare, perturb, sweep, sensitivity, calibrate, modes)")
    ap.add_argument("--out", default=os.path.join("out", "figures"),
                    help="folder for the figures and the report (default out/figures)")
    ap.add_argument("--report", action="store_true", help="also write report.md")
    ap.add_argument("--reference", metavar="FILE",
                    help="the paper's figures (default: data/reference.json beside the package or in the source tree)")
    a = ap.parse_args(argv)
    try:
        import numpy  # noqa: F401
    except ImportError:
        print("gearsim-plot: numpy is not installed; install it with python3 -m pip install 'gearsim[plot]' "
              "(or python3 -m pip install numpy)", file=sys.stderr)
        return 1
    from .common import MissingDependency
    try:
        written = render(a.dirs, a.out, a.report, a.reference)
    except MissingDependency as e:
        print(e, file=sys.stderr)
        return 1
    except FolderError as e:
        print(f"gearsim-plot: {e}", file=sys.stderr)
        return 2
    for w in written:
        print(w)
    return 0
