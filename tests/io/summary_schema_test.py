#!/usr/bin/env python3
"""Every command's summary.json against docs/summary.schema.json: run (with and without
rollback), ablate, compare, perturb (two shards) and merge. And the schema is not vacuous:
plausible wrong summaries (a metric that is null, a missing field, a count that is not an
integer, an unknown command, a stale schema_version) are refused.

usage: summary_schema_test.py GEARSIM SOURCE_DIR
"""
import copy
import json
import os
import subprocess
import sys
import tempfile

import jsonschema

failed = passed = 0


def check(name, ok):
    global failed, passed
    if ok:
        passed += 1
    else:
        failed += 1
        print("FAIL:", name)


def main():
    gearsim, src = sys.argv[1], sys.argv[2]
    with open(os.path.join(src, "docs", "summary.schema.json")) as f:
        schema = json.load(f)
    jsonschema.Draft7Validator.check_schema(schema)
    validator = jsonschema.Draft7Validator(schema)
    commands = {
        "run": ["run", "--trials", "3"],
        "norollback": ["run", "--trials", "3", "--no-rollback"],
        "ablate": ["ablate"],
        "compare": ["compare", "--set", "learning.trials=2"],
        "shard1": ["perturb", "--cases", "2", "--trials", "1", "--shard", "1/2"],
        "shard2": ["perturb", "--cases", "2", "--trials", "1", "--shard", "2/2"],
        "sweep": ["sweep", "--param", "contact.damping_N_s_per_m=3000:5000:2", "--values", "gear.teeth_pinion=24,25"],
        "sweep_learning": ["sweep", "--values", "contact.damping_N_s_per_m=4783", "--learning",
                           "--set", "learning.trials=1"],
        "sweep_shard1": ["sweep", "--param", "task.speed_rpm=900:1100:3", "--set", "task.profile=constant",
                         "--continuation", "both", "--shard", "1/2"],
        "sweep_shard2": ["sweep", "--param", "task.speed_rpm=900:1100:3", "--set", "task.profile=constant",
                         "--continuation", "both", "--shard", "2/2"],
        # a sensitivity study, a shard of one, the Ishigami model
        "sensitivity": ["sensitivity", "--method", "sobol", "--param", "contact.damping_N_s_per_m=3000:7000",
                        "--samples", "2", "--second-order"],
        "sensitivity_shard": ["sensitivity", "--method", "morris", "--param", "contact.damping_N_s_per_m=3000:7000",
                              "--samples", "2", "--shard", "1/2"],
        "ishigami": ["sensitivity", "--model", "ishigami", "--method", "morris", "--samples", "8"],
        # a drivetrain: per-mesh and per-shaft entries in every trial
        "two_stage": ["run", os.path.join(src, "configs", "examples", "two_stage.yaml"), "--trials", "1"],
        # several channels: the multichannel section, per-channel and per-mesh entries in every trial
        "two_stage_learning": ["run", os.path.join(src, "configs", "examples", "two_stage_learning.yaml"),
                               "--trials", "1", "--set", "learning.coordination=joint"],
    }
    summaries = {}
    with tempfile.TemporaryDirectory() as work:
        for name, args in commands.items():
            out = os.path.join(work, name)
            subprocess.run([gearsim] + args + ["--out", out], check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            with open(os.path.join(out, "summary.json")) as f:
                summaries[name] = json.load(f)
        merged = os.path.join(work, "merged")
        subprocess.run([gearsim, "merge", os.path.join(work, "shard1"), os.path.join(work, "shard2"), "--out", merged],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(merged, "summary.json")) as f:
            summaries["merge"] = json.load(f)
        tfile = os.path.join(work, "targets.yaml")
        with open(tfile, "w") as f:
            f.write("parameters:\n  - {key: contact.damping_N_s_per_m, min: 3000, max: 8000, scale: log}\n"
                    "  - {key: contact.separated_damping_N_s_per_m, min: 0, max: 10}\n"
                    "targets:\n  - {case: full, metric: mesh_force_ac_rms_kN, value: 1.5}\n"
                    "options: {global_evaluations: 6, local_evaluations: 8}\n")
        subprocess.run([gearsim, "calibrate", "--targets", tfile, "--out", os.path.join(work, "calibrate")], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(work, "calibrate", "summary.json")) as f:
            summaries["calibrate"] = json.load(f)
        merged_sweep = os.path.join(work, "merged_sweep")
        subprocess.run([gearsim, "merge", os.path.join(work, "sweep_shard1"), os.path.join(work, "sweep_shard2"),
                        "--out", merged_sweep], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(merged_sweep, "summary.json")) as f:
            summaries["merged_sweep"] = json.load(f)
    assert [m["name"] for m in summaries["two_stage"]["trials"][0]["meshes"]] == ["stage1", "stage2"]
    assert [x["name"] for x in summaries["two_stage"]["trials"][1]["shafts"]] == ["s1", "s2"]
    for name, s in summaries.items():
        errors = sorted(validator.iter_errors(s), key=lambda e: list(e.path))
        check(f"{name} summary is valid", not errors)
        for e in errors[:5]:
            print(f"   {name}: {'/'.join(map(str, e.path))}: {e.message[:200]}")

    # wrong summaries the schema must refuse
    run = summaries["run"]
    def refused(label, mutate, base=run):
        bad = copy.deepcopy(base)
        mutate(bad)
        check(f"refused: {label}", not validator.is_valid(bad))
    refused("a null metric", lambda s: s["trials"][1].__setitem__("dte_ac_rms_um", None))
    refused("a missing field", lambda s: s["trials"][0].pop("mesh_force_ac_rms_kN"))
    refused("a fractional count", lambda s: s["trials"][0].__setitem__("reengagements", 2.5))
    refused("an unknown command", lambda s: s.__setitem__("command", "runn"))
    refused("another schema_version", lambda s: s.__setitem__("schema_version", 2))
    refused("no selection", lambda s: s.pop("selected"))
    refused("a percentage past 100", lambda s: s["trials"][0].__setitem__("contact_loss_pct", 101.0))
    refused("an ablation case missing", lambda s: s["cases"].pop("no_tvms"), summaries["ablate"])
    refused("a null statistic of a complete batch",
            lambda s: s["statistics"]["dte_suppression_pct"].__setitem__("mean", None), summaries["merge"])
    refused("a sweep point with a null metric",
            lambda s: s["points"][0]["metrics"].__setitem__("dte_ac_rms_um", None), summaries["sweep"])
    refused("a sweep without its axes", lambda s: s["sweep"].pop("axes"), summaries["sweep"])
    check("a merged sweep holds both branches", len(summaries["merged_sweep"]["points"]) == 6)
    refused("a calibration without its parameters", lambda s: s["calibration"].pop("parameters"), summaries["calibrate"])
    check("an unidentifiable parameter has a null std and says so",
          summaries["calibrate"]["calibration"]["parameters"]["contact.separated_damping_N_s_per_m"]["std"] is None
          and not summaries["calibrate"]["calibration"]["parameters"]["contact.separated_damping_N_s_per_m"]["identifiable"])
    print(f"summary schema: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
