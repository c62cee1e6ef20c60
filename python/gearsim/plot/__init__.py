"""Draw the paper's figures from gearsim output folders, and write the report.

    python3 -m gearsim.plot DIR... [--out FIGDIR] [--report] [--reference FILE]
    gearsim-plot DIR...                                  (the same, installed)

Each DIR is recognised by its summary.json ("command": run, run --no-rollback, ablate,
compare, perturb, sweep, calibrate), and every one gets its figures; a figure that cannot be
drawn is named on stderr with the reason. Figures are written as PNG and PDF into FIGDIR
(default: out/figures). With --report, FIGDIR/report.md sets the paper's Table 1, Table 2 and
the section 3.5 and 3.6 figures beside ours, with the differences, and embeds the figures with
their captions. The paper's figures come from data/reference.json (found beside the package
or in the source tree; --reference names another).

From Python, render() returns the files it wrote, and on_figure(name, figure) sees each
finished matplotlib figure before it is saved. Needs numpy, matplotlib and (for trace.h5)
h5py: python3 -m pip install 'gearsim[plot]'. The plotting code itself uses no part of the
compiled module gearsim._core: from a source checkout where it is not built, scripts/plot.py
runs the same program."""

from .cli import main, render  # noqa: F401
