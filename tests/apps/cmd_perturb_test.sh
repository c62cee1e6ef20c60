#!/usr/bin/env bash
# The batch from the command line: GNU parallel running 2 shards and merge giving exactly
# the whole run; a batch killed mid-way and re-run ending with the same summary.
set -u
gearsim="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cfg="$src/configs/nominal.yaml"
args=(--cases 4 --trials 2 --seed 11)
fail=0; passed=0
check() { if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); fi; }
# two summaries equal in everything but their invocation block (command line, UTC time)
same_summary() {
  python3 -c 'import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for s in (a, b): s.pop("invocation", None)
sys.exit(0 if a == b else 1)' "$1" "$2"
}

"$gearsim" perturb "$cfg" "${args[@]}" --out "$work/whole" > /dev/null 2>&1
check "whole run" "[ -s '$work/whole/summary.json' ]"

# GNU parallel, one shard per job, then merge
parallel --will-cite "$gearsim" perturb "$cfg" "${args[@]}" --jobs 1 --shard {}/2 --out "$work/shard{}" \
  ::: 1 2 > /dev/null 2>&1
check "parallel shards" "[ -s '$work/shard1/summary.json' ] && [ -s '$work/shard2/summary.json' ]"
"$gearsim" merge "$work/shard1" "$work/shard2" --out "$work/merged" > /dev/null 2>&1
check "merge exit 0" "[ $? -eq 0 ]"
check "merged summary equals the whole run" "same_summary '$work/whole/summary.json' '$work/merged/summary.json'"
check "merged cases equal the whole run" "cmp -s '$work/whole/cases.csv' '$work/merged/cases.csv'"
"$gearsim" merge "$work/shard1" --out "$work/partial" > /dev/null 2> "$work/partial.err"
check "merge of an incomplete set fails with exit 2" "[ $? -eq 2 ] && grep -q missing '$work/partial.err'"

# kill a batch after its first finished case, then resume it (SIGTERM: a background job of
# a non-interactive shell ignores SIGINT; Ctrl-C at a terminal ends it the same way)
"$gearsim" perturb "$cfg" --cases 6 --trials 2 --seed 11 --jobs 1 --out "$work/int" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ -n "$(ls "$work/int/cases" 2> /dev/null | grep -E '^case_[0-9]+\.json$')" ] && break
  sleep 0.05
done
kill -TERM "$pid" 2> /dev/null; wait "$pid" 2> /dev/null
n_before=$(ls "$work/int/cases" | grep -cE '^case_[0-9]+\.json$')
check "interrupted before the end" "[ $n_before -ge 1 ] && [ $n_before -lt 6 ] && [ ! -e '$work/int/summary.json' ]"
"$gearsim" perturb "$cfg" --cases 6 --trials 2 --seed 11 --jobs 2 --out "$work/int" > "$work/resume.txt" 2>&1
check "resume reports resumed cases" "grep -q '($n_before resumed)' '$work/resume.txt'"
"$gearsim" perturb "$cfg" --cases 6 --trials 2 --seed 11 --jobs 2 --out "$work/fresh" > /dev/null 2>&1
check "resumed summary equals an uninterrupted run" "same_summary '$work/int/summary.json' '$work/fresh/summary.json'"
check "resumed cases equal an uninterrupted run" "cmp -s '$work/int/cases.csv' '$work/fresh/cases.csv'"

echo "perturb cli: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
