#!/usr/bin/env python3
"""trace.h5 as its users open it: h5py sees CF units, long names, the enum event kinds and
the role links; xarray (engine h5netcdf) gives `t` as the coordinate of every signal and
u_exec over (trial, t); ablate writes a group per case; perturb --save-traces one file
per case.

usage: trace_h5_tools_test.py GEARSIM
"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import xarray as xr

failed = passed = 0


def check(name, ok):
    global failed, passed
    if ok:
        passed += 1
    else:
        failed += 1
        print("FAIL:", name)


def te_spectrum_lines(gearsim, work):
    """The static TE's order spectrum in trace.h5 reads the config's lines within 0.1 %:
    configs/examples/te_spectrum.yaml, 12 / 4 / 1.5 um at mesh orders 1-3, a gear runout of
    15 um (order 0.5 of the pinion) and a pinion eccentricity of 5 um (order 1)."""
    cfg = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "configs", "examples", "te_spectrum.yaml")
    out = os.path.join(work, "te")
    subprocess.run([gearsim, "run", cfg, "--trials", "0", "--out", out], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with h5py.File(os.path.join(out, "trace.h5"), "r") as f:
        g = f["baseline/order_spectrum"]
        order, te = g["order"][:], g["te"][:]
        check("te spectrum unit", g["te"].attrs["units"] == "um")
        for o, amp in ((25, 12.0), (50, 4.0), (75, 1.5), (0.5, 15.0), (1.0, 5.0)):
            j = int(np.argmin(np.abs(order - o)))
            check(f"te spectrum order {o}: {te[j]:.5f} within 0.1 % of {amp}",
                  abs(order[j] - o) < 1e-12 and abs(te[j] / amp - 1) < 1e-3)


def main():
    gearsim = sys.argv[1]
    with tempfile.TemporaryDirectory() as work:
        te_spectrum_lines(gearsim, work)
        run = os.path.join(work, "run")
        # compressed by default (shuffle + deflate, gearsim's own chunk filter): readers need no plugin
        subprocess.run([gearsim, "run", "--trials", "3", "--out", run], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        path = os.path.join(run, "trace.h5")
        with h5py.File(path, "r") as f:
            x = f["baseline/x_rel"]
            check("units attribute", x.attrs["units"] == "m")
            check("long_name attribute", len(x.attrs["long_name"]) > 10)
            check("v_rel units in UDUNITS grammar", f["baseline/v_rel"].attrs["units"] == "m s-1")
            check("compressed", x.compression == "gzip" and x.shuffle)
            check("dte_um is x_rel in um", np.allclose(f["baseline/dte_um"][:], x[:] * 1e6))
            kinds = h5py.check_enum_dtype(f["baseline/events/kind"].dtype)
            check("event kinds are an enum with names", kinds is not None and "contact_loss" in kinds)
            check("the events are there", f["baseline/events/time"].shape[0] > 10)
            check("tradeoff is a link to a trial", "tradeoff" in f and "x_rel" in f["tradeoff"]
                  and f.get("tradeoff", getlink=True).__class__.__name__ == "SoftLink")
            check("config attribute", "config" in f.attrs and "gearsim_version" in f.attrs)
        ds = xr.open_dataset(path, group="baseline", engine="h5netcdf")
        check("xarray: t is the coordinate", "t" in ds.coords and ds["x_rel"].dims == ("t",))
        check("xarray: units carried", ds["F_mesh"].attrs.get("units") == "N")
        check("xarray: no phony dimensions", not any(d.startswith("phony") for d in ds.dims))
        ds.close()
        root = xr.open_dataset(path, engine="h5netcdf")
        check("xarray: u_exec over (trial, t)", root["u_exec"].dims == ("trial", "t"))
        check("xarray: trial index", list(root["trial"].values) == [0, 1, 2, 3])
        root.close()

        abl = os.path.join(work, "ablate")
        subprocess.run([gearsim, "ablate", "--out", abl], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        with h5py.File(os.path.join(abl, "trace.h5"), "r") as f:
            check("ablate: a group per case", {"full", "no_tvms", "combined_removal"} <= set(f.keys()))
        # perturb --save-traces: one complete file per case, and the same statistics as without
        pt, plain = os.path.join(work, "pt"), os.path.join(work, "plain")
        for out, extra in ((pt, ["--save-traces"]), (plain, [])):
            subprocess.run([gearsim, "perturb", "--cases", "3", "--trials", "2", "--jobs", "2", "--out", out] + extra,
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        files = sorted(os.listdir(os.path.join(pt, "traces")))
        check("perturb --save-traces: a file per case, no temporary left",
              files == ["case_00000.h5", "case_00001.h5", "case_00002.h5"])
        with h5py.File(os.path.join(pt, "traces", "case_00001.h5"), "r") as f:
            check("a case file has its baseline and trade-off trial", "baseline" in f and "tradeoff" in f
                  and f["u_exec"].shape[0] == 2 and "config" in f.attrs)
        check("perturb without --save-traces writes none", not os.path.exists(os.path.join(plain, "traces")))
        with open(os.path.join(pt, "cases.csv")) as a, open(os.path.join(plain, "cases.csv")) as b:
            check("the traces change no figure", a.read() == b.read())
    print(f"trace.h5 tools: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
