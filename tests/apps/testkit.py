"""What the Python end-to-end tests share: a named check that prints ok or FAIL and counts the
failures, running gearsim with an expected exit code, and reading files.

    from testkit import Checks
    t = Checks(gearsim)
    p = t.run(["run", cfg, "--out", d])          # SystemExit with the output on another exit code
    t.check("the run wrote its summary", os.path.exists(...), detail)
    sys.exit(t.finish("rig"))                      # prints "rig: N failed"; 1 if any failed"""
import csv
import subprocess


class Checks:
    def __init__(self, gearsim):
        self.gearsim = gearsim
        self.failures = []

    def check(self, name, ok, detail=""):
        print(("ok   " if ok else "FAIL ") + name + ("" if ok else ": " + str(detail)))
        if not ok:
            self.failures.append(name)
        return ok

    def run(self, args, code=0):
        p = subprocess.run([self.gearsim] + args, capture_output=True, text=True)
        if p.returncode != code:
            raise SystemExit(f"{args}: exit {p.returncode}, expected {code}\n{p.stdout[-1500:]}\n{p.stderr[-1500:]}")
        return p

    def finish(self, label):
        print(f"{label}: {len(self.failures)} failed")
        return 1 if self.failures else 0


def text(path):
    with open(path) as f:
        return f.read()


def table(path):
    """A CSV file's rows as dicts."""
    with open(path) as f:
        return list(csv.DictReader(f))
