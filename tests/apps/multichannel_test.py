"""gearsim run with several channels, end to end, from the files it writes: trace.h5 holds
u_exec/<actuator> (trial x t, in the actuator's unit) for every channel, every executed input is
inside its channel's bounds (read back from trace.h5 against summary.json's channel bounds),
no retained trial exceeds any mesh's acceptance limits against the last retained one, the CSV
format writes u_exec_<actuator>.csv, and bad channel keys are located errors (exit 2) that
write nothing.

usage: multichannel_test.py GEARSIM SOURCE_DIR
"""
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def main():
    gearsim, src = sys.argv[1], sys.argv[2]
    cfg = os.path.join(src, "configs", "examples", "two_stage_learning.yaml")
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
            print("FAIL:", what)

    with tempfile.TemporaryDirectory() as work:
        for coordination in ("parallel", "joint"):
            out = os.path.join(work, coordination)
            subprocess.run([gearsim, "run", cfg, "--trials", "3", "--save-trials", "all", "--out", out,
                            "--set", "learning.coordination=" + coordination],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            summary = json.load(open(os.path.join(out, "summary.json")))
            mc = summary["multichannel"]
            check(mc["coordination"] == coordination, coordination + ": summary names the coordination")
            check([c["actuator"] for c in mc["channels"]] == ["loa1", "loa2"], coordination + ": the channels")
            check(len(mc["H_um_per_unit"]) == 2 and len(mc["H_um_per_unit"][0]) == 2, coordination + ": H is 2 x 2")
            with h5py.File(os.path.join(out, "trace.h5"), "r") as h5:
                check("u_exec" in h5 and isinstance(h5["u_exec"], h5py.Group), coordination + ": u_exec is a group")
                for c in mc["channels"]:
                    u = h5["u_exec"][c["actuator"]][()]
                    check(u.shape == (4, h5["t"].shape[0]), coordination + ": u_exec/%s is trial x t" % c["actuator"])
                    check(h5["u_exec"][c["actuator"]].attrs["units"] in (b"kN", "kN"),
                          coordination + ": u_exec/%s is in kN" % c["actuator"])
                    check(np.all(u[0] == 0.0), coordination + ": the baseline's input is 0")
                    check(u.max() <= c["u_max_kN"] + 1e-12 and u.min() >= c["u_min_kN"] - 1e-12,
                          coordination + ": u_exec/%s inside its amplitude box" % c["actuator"])
                    check(np.abs(np.diff(u, axis=1)).max() <= c["du_max_kN"] + 1e-12,
                          coordination + ": u_exec/%s inside its increment bound" % c["actuator"])
                    check(np.abs(u[1:]).max() > 0.0, coordination + ": u_exec/%s learned something" % c["actuator"])
            # joint acceptance: a retained trial breaks no mesh's limits against the last retained one
            trials = summary["trials"]
            last = trials[0]
            for t in trials[1:]:
                if not t["retained"]:
                    continue
                for mesh in mc["meshes"]:
                    now = next(m for m in t["meshes"] if m["name"] == mesh)
                    ref = next(m for m in last["meshes"] if m["name"] == mesh)
                    check(now["contact_loss_pct"] <= ref["contact_loss_pct"] + 0.25 + 1e-12,
                          "%s trial %d: %s contact loss" % (coordination, t["trial"], mesh))
                    check(now["reengagements"] <= ref["reengagements"] + 3,
                          "%s trial %d: %s re-engagements" % (coordination, t["trial"], mesh))
                    check(now["mesh_force_peak_kN"] <= 1.05 * ref["mesh_force_peak_kN"] + 1e-12,
                          "%s trial %d: %s peak force" % (coordination, t["trial"], mesh))
                check(set(t["mesh_scores"]) == set(mc["meshes"]), "trial %d: scores per mesh" % t["trial"])
                last = t
        # the CSV format: one u_exec file per actuator
        out = os.path.join(work, "csv")
        subprocess.run([gearsim, "run", cfg, "--trials", "1", "--format", "csv", "--out", out], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for a in ("loa1", "loa2"):
            path = os.path.join(out, "u_exec_%s.csv" % a)
            check(os.path.exists(path), "csv: u_exec_%s.csv written" % a)
            if os.path.exists(path):
                check(open(path).readline().strip() == "t_s,u_exec_0_kN,u_exec_1_kN", "csv: its header")
        # modes --gains: the run's H, beside an identification on the nonlinear model
        out = os.path.join(work, "modes")
        r = subprocess.run([gearsim, "modes", cfg, "--gains", "--out", out], capture_output=True, text=True)
        check(r.returncode == 0 and "gain matrix H at 0 Hz" in r.stdout, "modes --gains prints the gain matrix")
        if r.returncode == 0:
            g = json.load(open(os.path.join(out, "modes.json")))["gains"]
            run_h = json.load(open(os.path.join(work, "parallel", "summary.json")))["multichannel"]["H_um_per_unit"]
            check(np.allclose(g["H_um_per_unit"], run_h, rtol=1e-12, atol=1e-15), "modes --gains: the run's H")
            fd = np.array(g["identified_um_per_unit"])
            check(np.all(np.isfinite(fd)) and abs(fd[0][0] - 4.0) < 1.0, "modes --gains: an identified H near it")
        # bad channel keys: located, exit 2, nothing written
        for sets, needle in (
            (["learning.channels=[{actuator: nosuch}]"], "learning.channels[0].actuator: 'nosuch' is not an actuator"),
            (["learning.channels=[{actuator: loa1}, {actuator: loa1}]"], "driven by two channels"),
            (["actuators[2].body=ref"], "an ideal speed source"),
            (["learning.channels=[{actuator: motor}]"], "does not move its feedback mesh"),
        ):
            out = os.path.join(work, "bad")
            args = [gearsim, "run", cfg, "--trials", "1", "--out", out]
            for s in sets:
                args += ["--set", s]
            r = subprocess.run(args, capture_output=True, text=True)
            check(r.returncode == 2, "%s: exit 2 (got %d: %s)" % (sets, r.returncode, r.stderr.strip()[-200:]))
            check(needle in r.stderr, "%s: says %r (got %s)" % (sets, needle, r.stderr.strip()[-300:]))
            check(not os.path.exists(out), "%s: nothing written" % sets)
    print("multichannel: %d failed" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
