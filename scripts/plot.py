#!/usr/bin/env python3
"""Draw the paper's figures from gearsim output folders, and write the report: a thin wrapper
over the gearsim.plot package (python/gearsim/plot) for a source checkout.

    python3 scripts/plot.py DIR... [--out FIGDIR] [--report] [--reference FILE]

The same as `python3 -m gearsim.plot` or `gearsim-plot` once installed. It works where the
compiled module gearsim._core is not built: gearsim/__init__.py (which imports it) is not run,
only the plot subpackage is loaded from python/gearsim."""

import os
import sys
import types

if "gearsim" not in sys.modules:
    # a bare package for gearsim, so that importing gearsim.plot skips gearsim/__init__.py
    package = types.ModuleType("gearsim")
    package.__path__ = [os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python", "gearsim")]
    sys.modules["gearsim"] = package

from gearsim.plot import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
