#!/usr/bin/env bash
# The command line as a user meets it: exit codes 0 / 2 / 3, one-line errors, and no
# output file left behind by a failed command.
set -u
gearsim="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fail=0; passed=0
check() {  # name, condition
  if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); fi
}

# a good run writes the summary and the trace
"$gearsim" run "$src/configs/nominal.yaml" --out "$work/ok" > "$work/ok.txt" 2>&1
check "run exit 0" "[ $? -eq 0 ]"
check "summary written" "[ -s '$work/ok/summary.json' ] && [ -s '$work/ok/trace.h5' ]"
check "no temp files" "[ -z \"\$(ls -A '$work/ok' | grep '^\.' | grep -vx '.gearsim')\" ]"

# csv format: one file per trial
"$gearsim" run "$src/configs/nominal.yaml" --out "$work/csv" --format csv > /dev/null 2>&1
check "csv exit 0" "[ $? -eq 0 ]"
check "csv trace" "[ \$(head -1 '$work/csv/baseline.csv' | tr ',' '\n' | wc -l) -eq 20 ]"

# a drivetrain's ablation: each case on the whole train and on each mesh alone, a table per mesh
"$gearsim" ablate "$src/configs/examples/two_stage.yaml" --out "$work/ab2" --set task.horizon_s=0.9 \
  --set windows.steady_start_s=0.85 --set learning.window_end_s=0.85 > "$work/ab2.txt" 2>&1
check "drivetrain ablate exit 0" "[ $? -eq 0 ]"
check "a mesh's case in the summary" "grep -q '\"stage2.no_tvms\"' '$work/ab2/summary.json'"
check "per-mesh table" "grep -q '^stage2.no_tvms  *[0-9.]* / [0-9.]* / [0-9.]* / [0-9]*  *[0-9.]* / ' '$work/ab2.txt'"

# a non-physical value: exit 2, one line file:line:col: key: message, nothing written
sed 's/half_backlash_um: 150.0/half_backlash_um: -3/' "$src/configs/nominal.yaml" > "$work/bad.yaml"
"$gearsim" run "$work/bad.yaml" --out "$work/bad" > "$work/bad.out" 2> "$work/bad.err"
check "bad input exit 2" "[ $? -eq 2 ]"
check "one error line" "[ \$(wc -l < '$work/bad.err') -eq 1 ]"
check "error form" "grep -qE '^gearsim: .*bad.yaml:[0-9]+:[0-9]+: contact.half_backlash_um: ' '$work/bad.err'"
check "nothing written on bad input" "[ ! -e '$work/bad' ]"

# an absurd value is refused by its sanity bound (it ran and printed DTE -nan, exit 0)
for k in 1e-300 1e-200 300; do
  "$gearsim" run --trials 0 --set stiffness.mean_N_per_m=$k --out "$work/absurd" > /dev/null 2> "$work/absurd.err"
  check "stiffness $k N/m refused (exit 2, the sanity bound named)" "[ \$? -eq 2 ] && grep -q 'sanity bound' '$work/absurd.err' && [ ! -e '$work/absurd' ]"
done

# plausibility: the derived quantities on stdout; a unit slip warned (stderr), an error with --strict
"$gearsim" run --trials 0 --set contact.half_backlash_um=0.00015 --out "$work/slip" > "$work/slip.out" 2> "$work/slip.err"
check "a backlash in metres runs, with a warning naming the key" "[ \$? -eq 0 ] && grep -q 'warning: contact.half_backlash_um: .*metres typed as um' '$work/slip.err'"
check "the derived quantities on stdout" "grep -q '^derived: f_n .* Hz, damping ratio' '$work/slip.out'"
"$gearsim" run --trials 0 --strict --set contact.half_backlash_um=0.00015 --out "$work/strict" > /dev/null 2> "$work/strict.err"
check "--strict: exit 2, nothing written" "[ \$? -eq 2 ] && grep -q -- '--strict' '$work/strict.err' && [ ! -e '$work/strict' ]"
"$gearsim" run --trials 0 --strict --out "$work/nominal_strict" > /dev/null 2>&1
check "the nominal case passes --strict" "[ \$? -eq 0 ]"

# a misspelled key
sed 's/teeth_gear:/teeth_gaer:/' "$src/configs/nominal.yaml" > "$work/typo.yaml"
"$gearsim" ablate "$work/typo.yaml" --out "$work/typo" > /dev/null 2> "$work/typo.err"
check "typo exit 2" "[ $? -eq 2 ]"
check "typo suggestion" "grep -q \"did you mean 'teeth_gear'\" '$work/typo.err'"

# a misspelt flag gets "did you mean", like a subcommand or a key
"$gearsim" run --trails 3 > /dev/null 2> "$work/flag.err"
check "a flag typo: exit 2, did you mean --trials" "[ \$? -eq 2 ] && grep -q \"did you mean '--trials'\" '$work/flag.err'"

# an unknown option is bad input too
"$gearsim" run "$src/configs/nominal.yaml" --no-such-flag > /dev/null 2>&1
check "bad flag exit 2" "[ $? -eq 2 ]"

# a solver failure: exit 3, time and state in the message, no partial file
sed 's/max_step_s: 1.0e-4 /max_step_s: 1.0e-4\n  max_steps: 50/' "$src/configs/nominal.yaml" > "$work/fail.yaml"
"$gearsim" run "$work/fail.yaml" --out "$work/fail" > /dev/null 2> "$work/fail.err"
check "solver failure exit 3" "[ $? -eq 3 ]"
check "failure reports time and state" "grep -q 'at t = .*x_rel' '$work/fail.err'"
check "nothing written on failure" "[ ! -e '$work/fail' ]"

# the config from standard input, and --set overrides recorded in the summary
"$gearsim" run - --trials 0 --set contact.damping_N_s_per_m=5000 --out "$work/stdin" < "$src/configs/nominal.yaml" > /dev/null 2>&1
check "config from stdin exit 0" "[ $? -eq 0 ]"
check "override recorded" "grep -q 'contact.damping_N_s_per_m=5000' '$work/stdin/summary.json'"
"$gearsim" ablate "$src/configs/nominal.yaml" --set contact.half_backlash_um=-1 --out "$work/badset" > /dev/null 2> "$work/badset.err"
check "bad --set exit 2" "[ $? -eq 2 ]"
check "bad --set names the flag" "grep -qx 'gearsim: --set contact.half_backlash_um=-1: b_half must be >= 0' '$work/badset.err'"
check "nothing written on bad --set" "[ ! -e '$work/badset' ]"

# no config: the built-in nominal case, said on stderr, the same config hash as the file
(cd "$work" && "$gearsim" run --trials 0 --out "$work/builtin" > /dev/null 2> "$work/builtin.err")
check "no config exit 0" "[ $? -eq 0 ]"
check "no config said on stderr" "grep -q 'built-in nominal case' '$work/builtin.err'"
"$gearsim" run "$src/configs/nominal.yaml" --trials 0 --out "$work/file0" > /dev/null 2>&1
hash_of() { grep -o '"config_hash": "[0-9a-f]*"' "$1/summary.json"; }
check "built-in hash = file hash" "[ -n \"\$(hash_of '$work/builtin')\" ] && [ \"\$(hash_of '$work/builtin')\" = \"\$(hash_of '$work/file0')\" ]"
check "gearsim config prints nominal.yaml" "\"$gearsim\" config | cmp -s - '$src/configs/nominal.yaml'"
"$gearsim" config --resolved --set task.horizon_s=3 > "$work/resolved.yaml" 2> /dev/null
check "config --resolved applies --set" "grep -q 'horizon_s: 3' '$work/resolved.yaml'"
# a config that does not exist: exit 2 and a hint
(cd "$src" && "$gearsim" run nominal.yaml --out "$work/missing" > /dev/null 2> "$work/missing.err")
check "missing config exit 2" "[ $? -eq 2 ]"
check "missing config hint lists configs/" "grep -q 'configs/nominal.yaml' '$work/missing.err' && grep -q 'gearsim config' '$work/missing.err'"

# every key listed, and the reference page and schema print
check "keys lists every key" "[ \$(\"$gearsim\" keys | wc -l) -gt 85 ]"
check "keys --schema is JSON" "\"$gearsim\" keys --schema | grep -q '\"\$schema\"'"

# --- faults: nothing lost, nothing that looks valid and is not
# an output folder that cannot be written: exit 4 naming it, before anything is simulated
start=$(date +%s)
"$gearsim" run "$src/configs/nominal.yaml" --out /proc/gearsim_cannot_write > /dev/null 2> "$work/ro.err"
check "unwritable output exit 4" "[ $? -eq 4 ]"
check "unwritable output named" "grep -q '/proc/gearsim_cannot_write' '$work/ro.err'"
check "unwritable output found before simulating" "[ \$(( \$(date +%s) - start )) -lt 5 ]"
# a dangling symbolic link as --out
ln -s "$work/nowhere" "$work/dangling"
"$gearsim" run "$src/configs/nominal.yaml" --trials 0 --out "$work/dangling" > /dev/null 2> "$work/dl.err"
check "dangling link exit 2" "[ $? -eq 2 ] && grep -q 'dangling symbolic link' '$work/dl.err'"
# a new run replaces the folder: no file of an earlier run survives beside the new summary
"$gearsim" run "$src/configs/nominal.yaml" --trials 0 --format csv --out "$work/csv" > /dev/null 2>&1
check "stale tradeoff.csv removed" "[ ! -e '$work/csv/tradeoff.csv' ] && [ ! -e '$work/csv/u_exec.csv.tmp' ] && [ -s '$work/csv/summary.json' ]"
check "no staging folder left" "[ -z \"\$(ls -A '$work' | grep '^\.')\" ]"

# merge: never over a non-empty folder without --force; a run folder or a truncated summary is named
"$gearsim" perturb "$src/configs/nominal.yaml" --cases 2 --trials 1 --out "$work/p" > /dev/null 2>&1
"$gearsim" merge "$work/p" --out "$work/ok" > /dev/null 2> "$work/m1.err"
check "merge over a non-empty folder exit 2" "[ $? -eq 2 ] && grep -q 'force' '$work/m1.err'"
"$gearsim" merge "$work/p" --out "$work/ok" --force > /dev/null 2>&1
check "merge --force replaces it" "[ $? -eq 0 ] && [ -s '$work/ok/cases.csv' ] && [ ! -e '$work/ok/trace.h5' ]"
"$gearsim" merge "$work/stdin" --out "$work/m2" > /dev/null 2> "$work/m2.err"
check "merge of a run folder exit 2, named" "[ $? -eq 2 ] && grep -q 'stdin/summary.json: the summary of a .run. folder' '$work/m2.err'"
cp -r "$work/p" "$work/trunc"; head -c 100 "$work/p/summary.json" > "$work/trunc/summary.json"
"$gearsim" merge "$work/trunc" --out "$work/m3" > /dev/null 2> "$work/m3.err"
check "merge of a truncated summary exit 2, named" "[ $? -eq 2 ] && grep -q 'trunc/summary.json: not valid JSON' '$work/m3.err'"

# a corrupt journal entry is computed again, with a warning, to the same result
cp "$work/p/cases.csv" "$work/p_cases.csv"
printf '{"batch": "x", "rec' > "$work/p/cases/case_000001.json"
"$gearsim" perturb "$src/configs/nominal.yaml" --cases 2 --trials 1 --out "$work/p" > "$work/res.out" 2> "$work/res.err"
check "corrupt entry recomputed" "[ $? -eq 0 ] && grep -q 'case_000001.json is not a complete journal entry' '$work/res.err' && grep -q '(1 resumed)' '$work/res.out'"
check "recomputed cases equal" "cmp -s '$work/p/cases.csv' '$work/p_cases.csv'"

# one process per batch folder
"$gearsim" perturb "$src/configs/nominal.yaml" --cases 4 --trials 2 --jobs 1 --out "$work/lock" > /dev/null 2>&1 &
first=$!
for _ in $(seq 1 100); do [ -e "$work/lock/.lock" ] && break; sleep 0.05; done
"$gearsim" perturb "$src/configs/nominal.yaml" --cases 4 --trials 2 --jobs 1 --out "$work/lock" > /dev/null 2> "$work/lock.err"
check "a second process is refused" "[ $? -eq 2 ] && grep -q 'in use by another gearsim (pid $first)' '$work/lock.err'"
wait "$first"
check "the first process finishes" "[ $? -eq 0 ] && [ -s '$work/lock/summary.json' ]"

# an all-failed batch is not a success; an empty shard says so
"$gearsim" perturb "$src/configs/nominal.yaml" --cases 2 --trials 1 --set numerics.max_steps=50 --out "$work/allfail" > /dev/null 2> "$work/af.err"
check "all-failed batch exit 3" "[ $? -eq 3 ] && grep -q 'every case failed' '$work/af.err'"
check "all-failed statistics null" "grep -q '\"dte_suppression_pct\": null' '$work/allfail/summary.json'"
"$gearsim" perturb "$src/configs/nominal.yaml" --cases 2 --trials 1 --shard 3/3 --out "$work/empty" > "$work/empty.out" 2>&1
check "empty shard exit 0, says no cases" "[ $? -eq 0 ] && grep -q 'no cases in this shard' '$work/empty.out'"

# --jobs: the affinity mask, and a clear range
if command -v taskset > /dev/null; then
  taskset -c 0 "$gearsim" perturb "$src/configs/nominal.yaml" --cases 1 --trials 0 --out "$work/aff" > "$work/aff.out" 2>&1
  check "jobs follow the affinity mask" "grep -q 'with 1 jobs' '$work/aff.out'"
fi
"$gearsim" perturb "$src/configs/nominal.yaml" --jobs -1 > /dev/null 2> "$work/jobs.err"
check "bad --jobs exit 2, short message" "[ $? -eq 2 ] && [ \$(wc -c < '$work/jobs.err') -lt 300 ]"
"$gearsim" --help | grep -q 'Exit codes: 0 done; 2 bad input'
check "exit codes in --help" "[ $? -eq 0 ]"

# every example of configs/examples loads with its tables and no warning (a key given but unused)
for ex in "$src"/configs/examples/*.yaml; do
  (cd "$work" && "$gearsim" config --resolved "$ex" > "$work/ex.yaml" 2> "$work/ex.err")
  check "example $(basename "$ex") loads from another folder" "[ $? -eq 0 ] && [ ! -s '$work/ex.err' ]"
done
# a bad table: the CSV's file:line:col, exit 2, nothing written
printf 't_s,speed_rpm\n0,0\n1.0,600\n0.5,600\n2.0,600\n' > "$work/bad_cycle.csv"
"$gearsim" run "$src/configs/examples/speed_table.yaml" --set task.table_file="$work/bad_cycle.csv" --out "$work/badtable" > /dev/null 2> "$work/badtable.err"
check "bad table exit 2" "[ $? -eq 2 ]"
check "bad table names the CSV row" "grep -q 'bad_cycle.csv:4:1: task.table_file: t_s: t_s must increase strictly' '$work/badtable.err'"
check "bad table writes nothing" "[ ! -e '$work/badtable' ]"

# CLI messages a user can act on: the nearest subcommand, a whole number, a short range
"$gearsim" rnu > /dev/null 2> "$work/sub.err"
check "misspelt subcommand: exit 2, the nearest named" "[ $? -eq 2 ] && grep -q \"did you mean 'run'\" '$work/sub.err'"
"$gearsim" perturb --cases 1e2 > /dev/null 2> "$work/conv.err"
check "--cases 1e2: exit 2, expected a whole number" "[ $? -eq 2 ] && grep -q \"expected a whole number, got '1e2'\" '$work/conv.err'"
"$gearsim" run --trials -3 > /dev/null 2> "$work/neg.err"
check "--trials -3: exit 2, a short message" "[ $? -eq 2 ] && grep -q 'must be >= 0, got -3' '$work/neg.err' && [ \$(wc -c < '$work/neg.err') -lt 200 ]"

echo "cli: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
