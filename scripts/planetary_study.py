#!/usr/bin/env python3
"""The planetary study of docs/planetary.md, on configs/examples/planetary.yaml:

1. load sharing: the load-sharing factor against planet 1's tangential pin error (0-50 um),
   the sun on its 1e8 N/m bearing and floating on 1e7 and 1e6 N/m ones, at a constant
   600 rpm carrier speed (one `gearsim run --trials 0` each); the figure
   planetary_load_sharing.png and fig_planet_forces (the 20 um case) go to --figures;
2. learning (configs/examples/planetary_learning.yaml, 10 trials each, one of 30): five line-of-action
   channels on the sun-planet meshes, parallel and joint, learning from the DTE and from the
   deflection net of the TE (measurement.dte: deflection), and a sun torque alone.
The tables (markdown) go to stdout.

    python3 scripts/planetary_study.py build/release/gearsim [--work DIR] [--figures DIR] [--jobs 2]
"""

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile
import types

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
if "gearsim" not in sys.modules:
    # the plot subpackage alone, as scripts/plot.py loads it (no compiled module needed)
    package = types.ModuleType("gearsim")
    package.__path__ = [os.path.join(SRC, "python", "gearsim")]
    sys.modules["gearsim"] = package
PLANETARY = os.path.join(SRC, "configs", "examples", "planetary.yaml")
LEARNING = os.path.join(SRC, "configs", "examples", "planetary_learning.yaml")
SET = "drivetrain.planetary_sets[0]"
CONSTANT = ["task.profile=constant", "task.speed_rpm=600", "task.horizon_s=1.0", "learning.trials=0"]
ERRORS_UM = [0, 10, 20, 30, 40, 50]
SUN_BEARINGS = [(1e8, "sun on its 1e8 N/m bearing"), (1e7, "sun floating, 1e7 N/m"), (1e6, "sun floating, 1e6 N/m")]
# the gains at the mesh frequency at the high speed, 66 teeth x 600 rpm / 60 = 660 Hz (the
# static gains misjudge the response there, 60 Hz below the 721 Hz translational pair)
AT_MESH = "learning.gain_frequency_Hz=660"
FIVE = ("learning.channels=[" + ", ".join(f"{{actuator: f{k}, feedback_mesh: ps1.sun_planet{k}}}" for k in range(1, 6))
        + "]")
TORQUE = "learning.channels=[{actuator: sun_torque, feedback_mesh: ps1.sun_planet1}]"


def run(gearsim, config, out, sets):
    args = [gearsim, "run", config, "--out", out, "--force"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return json.load(open(os.path.join(out, "summary.json")))


def sharing_cases():
    return [(kb, label, e) for kb, label in SUN_BEARINGS for e in ERRORS_UM]


def learning_cases():
    on_dte = "measurement.dte=true"
    return [("five line-of-action channels, parallel", [FIVE, "learning.coordination=parallel", AT_MESH, on_dte]),
            ("five line-of-action channels, joint", [FIVE, "learning.coordination=joint", AT_MESH, on_dte]),
            ("sun torque alone", [TORQUE, "learning.coordination=joint", AT_MESH, on_dte]),
            ("five channels on the deflection x - e, parallel",
             [FIVE, "learning.coordination=parallel", AT_MESH, "measurement.dte=deflection"]),
            ("five channels on the deflection x - e, joint",
             [FIVE, "learning.coordination=joint", AT_MESH, "measurement.dte=deflection"]),
            ("five channels on the deflection x - e, joint, 30 trials",
             [FIVE, "learning.coordination=joint", AT_MESH, "measurement.dte=deflection", "learning.trials=30"])]


def learning_row(summary):
    trials = summary["trials"]
    sel = summary["selected"]["tradeoff"]["trial"]
    base = {m["name"]: m for m in trials[0]["meshes"]}
    pick = {m["name"]: m for m in trials[sel]["meshes"]} if sel > 0 else base
    def red(kind, key):
        v = [100 * (base[n][key] - pick[n][key]) / base[n][key] for n in base if n.startswith("ps1." + kind)]
        return min(v), max(v)
    return dict(pick=sel, rejected=len(summary["rejected"]), sun=red("sun", "mesh_force_ac_rms_kN"),
                ring=red("ring", "mesh_force_ac_rms_kN"), sun_dte=red("sun", "dte_ac_rms_um"),
                ls0=trials[0]["load_sharing_factor"]["ps1"], ls=trials[sel]["load_sharing_factor"]["ps1"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("gearsim")
    ap.add_argument("--work", default=None)
    ap.add_argument("--figures", default=None, help="folder for the figures (default: the work folder)")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="planetary_study_")
    figures = a.figures or work
    os.makedirs(figures, exist_ok=True)
    gearsim = os.path.abspath(a.gearsim)

    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        share = {}
        futures = {}
        for i, (kb, label, e) in enumerate(sharing_cases()):
            sets = CONSTANT + [f"{SET}.planets.position_error_um=[{e}, 0, 0, 0, 0]",
                               f"drivetrain.bearings[0].stiffness_N_per_m={kb:g}"]
            futures[pool.submit(run, gearsim, PLANETARY, os.path.join(work, f"share{i:02d}"), sets)] = (label, e)
        learn = {pool.submit(run, gearsim, LEARNING, os.path.join(work, f"learn{i}"), sets): label
                 for i, (label, sets) in enumerate(learning_cases())}
        for f, (label, e) in futures.items():
            share.setdefault(label, {})[e] = f.result()["trials"][0]["load_sharing_factor"]["ps1"]
        rows = [(learn[f], learning_row(f.result())) for f in learn]

    print("| planet 1's pin error [um] | " + " | ".join(label for _, label in SUN_BEARINGS) + " |")
    print("|---|" + "---|" * len(SUN_BEARINGS))
    for e in ERRORS_UM:
        print(f"| {e} | " + " | ".join(f"{share[label][e]:.3f}" for _, label in SUN_BEARINGS) + " |")
    print()
    print("| case | pick | sun-planet meshes F [%] | ring-planet meshes F [%] | sun-planet DTE [%] | "
          "load sharing (baseline, pick) | rejected |")
    print("|---|---|---|---|---|---|---|")
    order = [label for label, _ in learning_cases()]
    for label, r in sorted(rows, key=lambda x: order.index(x[0])):
        print(f"| {label} | {r['pick']} | {r['sun'][0]:+.1f} .. {r['sun'][1]:+.1f} | {r['ring'][0]:+.1f} .. "
              f"{r['ring'][1]:+.1f} | {r['sun_dte'][0]:+.1f} .. {r['sun_dte'][1]:+.1f} | {r['ls0']:.4f}, {r['ls']:.4f} | "
              f"{r['rejected']} |")

    from gearsim.plot import planetary
    from gearsim.plot.common import Output, Traces, load_summary
    out = Output(figures)
    study = {"series": [{"label": label, "position_error_um": ERRORS_UM,
                         "load_sharing_factor": [share[label][e] for e in ERRORS_UM]} for _, label in SUN_BEARINGS]}
    planetary.fig_load_sharing(study, out)
    twenty = os.path.join(work, f"share{ERRORS_UM.index(20):02d}")
    planetary.fig_planet_forces(load_summary(twenty), Traces(twenty), out)
    print("\nfigures: " + ", ".join(os.path.join(figures, n + ".png") for n in out.figures), file=sys.stderr)


if __name__ == "__main__":
    main()
