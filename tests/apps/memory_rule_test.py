"""gearsim run keeps records within --kept-records-mib and writes the same files either way:
with a budget of 0 no record is kept (the baseline's neither, as on a 200 s horizon, whose
baseline alone is larger than the 256 MiB default), and trace.h5 (every trial, --save-trials
all), the CSV traces and summary.json's figures are those of the default run, value for value,
the sample times included. Run on the pair and on the two-channel two-stage example.

usage: memory_rule_test.py GEARSIM SOURCE_DIR
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

# what differs between two invocations by design: timing, the invocation itself
VOLATILE = re.compile(r"(wall_s|integration_s|created_utc|invocation|argv|out_dir)")


def leaves(node, prefix=""):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, prefix + "." + k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from leaves(v, "%s[%d]" % (prefix, i))
    else:
        yield prefix, node


def datasets(group, prefix=""):
    for k in group:
        item = group[k]
        if isinstance(item, h5py.Group):
            yield from datasets(item, prefix + "/" + k)
        else:
            yield prefix + "/" + k, item[()]


def main():
    gearsim, src = sys.argv[1], sys.argv[2]
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
            print("FAIL:", what)

    configs = {"pair": os.path.join(src, "configs", "nominal.yaml"),
               "two channels": os.path.join(src, "configs", "examples", "two_stage_learning.yaml")}
    with tempfile.TemporaryDirectory() as work:
        for label, cfg in configs.items():
            for fmt in ("h5", "csv"):
                outs = {}
                for budget in (None, "0"):
                    out = os.path.join(work, "%s-%s-%s" % (label.replace(" ", "_"), fmt, budget))
                    args = [gearsim, "run", cfg, "--trials", "3", "--save-trials", "all", "--format", fmt, "--out", out]
                    if budget is not None:
                        args += ["--kept-records-mib", budget]
                    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                    outs[budget] = out
                a, b = outs[None], outs["0"]
                what = "%s, %s: " % (label, fmt)
                sa = dict(leaves(json.load(open(os.path.join(a, "summary.json")))))
                sb = dict(leaves(json.load(open(os.path.join(b, "summary.json")))))
                differ = [k for k in sa if not VOLATILE.search(k) and sa[k] != sb.get(k)]
                check(not differ, what + "summary.json's values the same (differ: %s)" % differ[:5])
                check(len(sa) > 300, what + "summary.json read (%d values)" % len(sa))
                files = sorted(os.listdir(a))
                check(files == sorted(os.listdir(b)), what + "the same files")
                if fmt == "h5":
                    with h5py.File(os.path.join(a, "trace.h5"), "r") as ha, h5py.File(os.path.join(b, "trace.h5"), "r") as hb:
                        da, db = dict(datasets(ha)), dict(datasets(hb))
                        check(sorted(da) == sorted(db), what + "the same datasets")
                        check("/baseline/x_rel_m" in da or any(k.startswith("/baseline/") for k in da),
                              what + "the baseline written")
                        check(da["/t"].shape[0] == 20001 and np.array_equal(da["/t"], db["/t"]),
                              what + "the sample times, 20001 of them")
                        bad = [k for k in da if k in db and not np.array_equal(da[k], db[k])]
                        check(not bad, what + "every dataset equal (differ: %s)" % bad[:5])
                        check(len(da) > 50, what + "trace.h5 read (%d datasets)" % len(da))
                else:
                    for f in files:
                        if f == "summary.json":
                            continue
                        same = open(os.path.join(a, f), "rb").read() == open(os.path.join(b, f), "rb").read()
                        check(same, what + f + " byte for byte")
                    check("baseline.csv" in files, what + "baseline.csv written")
    if failures:
        print("%d failure(s)" % len(failures))
        return 1
    print("memory rule: the same files with no record kept")
    return 0


if __name__ == "__main__":
    sys.exit(main())
