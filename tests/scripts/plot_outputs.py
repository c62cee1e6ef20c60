"""Short outputs of every command for the plotting tests (plot_test.py, plot_layout_test.py)."""

import os
import subprocess


def sh(*args):
    """Runs a command; its output is shown only when it fails. Returns its exit code."""
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
    return r.returncode


FRF = ["--set", "task.profile=constant", "--set", "task.horizon_s=0.3", "--set", "task.settle_s=0.1",
       "--set", "windows.mid_start_s=0", "--set", "windows.mid_end_s=0.2", "--set", "windows.steady_start_s=0",
       "--set", "learning.window_start_s=0.1", "--set", "learning.window_end_s=0.3",
       "--set", "learning.window_ramp_s=0.02", "--param", "task.speed_rpm=1500:2000:6", "--continuation", "both"]
TARGETS = ("parameters:\n  - {key: contact.damping_N_s_per_m, min: 3000, max: 8000, scale: log}\n"
           "targets:\n  - {case: full, metric: mesh_force_ac_rms_kN, value: 1.5}\n"
           "options: {global_evaluations: 6, local_evaluations: 8}\n")


def make(gearsim, src, w, check, cases=4, case_trials=2):
    """Every command's folder under w: {kind: folder}; check(name, ok) records each command."""
    cfg = os.path.join(src, "configs", "nominal.yaml")
    d = {k: os.path.join(w, k) for k in ("run", "norollback", "ablate", "compare", "perturb", "frf", "map", "cal")}
    check("run", sh(gearsim, "run", cfg, "--trials", "6", "--out", d["run"]) == 0)
    check("run --no-rollback", sh(gearsim, "run", cfg, "--trials", "3", "--no-rollback", "--out", d["norollback"]) == 0)
    check("ablate", sh(gearsim, "ablate", cfg, "--out", d["ablate"]) == 0)
    check("compare", sh(gearsim, "compare", cfg, "--out", d["compare"]) == 0)
    check("perturb", sh(gearsim, "perturb", cfg, "--cases", cases, "--trials", case_trials, "--out", d["perturb"]) == 0)
    check("sweep (frequency response)", sh(gearsim, "sweep", cfg, *FRF, "--out", d["frf"]) == 0)
    check("sweep (two keys)", sh(gearsim, "sweep", cfg, "--param", "contact.damping_N_s_per_m=3000:6000:2",
                                 "--values", "contact.half_backlash_um=100,150", "--out", d["map"]) == 0)
    tfile = os.path.join(w, "targets.yaml")
    with open(tfile, "w") as f:
        f.write(TARGETS)
    check("calibrate", sh(gearsim, "calibrate", "--targets", tfile, "--out", d["cal"]) == 0)
    # several channels on a two-stage drivetrain (its figures are drawn apart: they would share names)
    d["multichannel"] = os.path.join(w, "multichannel")
    check("run (several channels)", sh(gearsim, "run", os.path.join(src, "configs", "examples", "two_stage_learning.yaml"),
                                       "--trials", "3", "--set", "learning.coordination=joint",
                                       "--out", d["multichannel"]) == 0)
    # a planetary set at a constant carrier speed, two revolutions in the mid window
    d["planetary"] = os.path.join(w, "planetary")
    check("run (planetary set)", sh(gearsim, "run", os.path.join(src, "configs", "examples", "planetary.yaml"),
                                    "--trials", "0", "--set", "task.profile=constant", "--set", "task.speed_rpm=600",
                                    "--set", "task.horizon_s=0.4", "--set", "windows.mid_start_s=0.1",
                                    "--set", "windows.mid_end_s=0.4", "--set", "windows.steady_start_s=0.1",
                                    "--out", d["planetary"]) == 0)
    return d
