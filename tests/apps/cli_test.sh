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
check "no temp files" "[ -z \"\$(ls -A '$work/ok' | grep '^\.')\" ]"

# csv format: one file per trial
"$gearsim" run "$src/configs/nominal.yaml" --out "$work/csv" --format csv > /dev/null 2>&1
check "csv exit 0" "[ $? -eq 0 ]"
check "csv trace" "[ \$(head -1 '$work/csv/baseline.csv' | tr ',' '\n' | wc -l) -eq 15 ]"

# a non-physical value: exit 2, one line file:line:col: key: message, nothing written
sed 's/half_backlash_um: 150.0/half_backlash_um: -3/' "$src/configs/nominal.yaml" > "$work/bad.yaml"
"$gearsim" run "$work/bad.yaml" --out "$work/bad" > "$work/bad.out" 2> "$work/bad.err"
check "bad input exit 2" "[ $? -eq 2 ]"
check "one error line" "[ \$(wc -l < '$work/bad.err') -eq 1 ]"
check "error form" "grep -qE '^gearsim: .*bad.yaml:[0-9]+:[0-9]+: contact.half_backlash_um: ' '$work/bad.err'"
check "nothing written on bad input" "[ ! -e '$work/bad' ]"

# a misspelled key
sed 's/teeth_gear:/teeth_gaer:/' "$src/configs/nominal.yaml" > "$work/typo.yaml"
"$gearsim" ablate "$work/typo.yaml" --out "$work/typo" > /dev/null 2> "$work/typo.err"
check "typo exit 2" "[ $? -eq 2 ]"
check "typo suggestion" "grep -q \"did you mean 'teeth_gear'\" '$work/typo.err'"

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

# every key listed, and the reference page and schema print
check "keys lists every key" "[ \$(\"$gearsim\" keys | wc -l) -gt 85 ]"
check "keys --schema is JSON" "\"$gearsim\" keys --schema | grep -q '\"\$schema\"'"

echo "cli: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
