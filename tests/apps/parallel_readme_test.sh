#!/usr/bin/env bash
# The README's GNU parallel example as written (shards and merge), for 4 cases in 2 shards
# instead of 10000 in 8, gearsim on PATH: the merge equals a whole run (cases.csv byte for
# byte, summary.json in everything but the invocation).
set -u
gearsim="$1"; src="$2"
# shellcheck source=same_as_whole.sh
source "$(dirname "$0")/same_as_whole.sh"
command -v parallel > /dev/null || { echo "parallel: GNU parallel not installed: skipped"; exit 77; }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fail=0; passed=0
check() {  # name, condition
  if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); return 1; fi
}
mkdir -p "$work/bin" && ln -s "$(readlink -f "$gearsim")" "$work/bin/gearsim"
export PATH="$work/bin:$PATH"
cd "$work" || exit 1
mkdir -p configs && cp "$src/configs/nominal.yaml" configs/
run_line="$(grep -m1 '^parallel gearsim perturb ' "$src/README.md")"
merge_line="$(grep -A1 -m1 '^parallel gearsim perturb ' "$src/README.md" | tail -1)"
check "the README's lines were found" "[ -n \"\$run_line\" ] && [[ \"\$merge_line\" == 'gearsim merge '* ]]" || exit 1
run_line="$(sed -e 's/--cases 10000/--cases 4/' -e 's|{}/8|{}/2|' -e 's/seq 1 8/seq 1 2/' <<< "$run_line")"
bash -c "${run_line/parallel /parallel --will-cite }" > "$work/parallel.log" 2>&1
check "the shards ran" "[ $? -eq 0 ] && [ -s out/big/shard1/summary.json ] && [ -s out/big/shard2/summary.json ]" ||
  tail -20 "$work/parallel.log"
bash -c "$merge_line" > "$work/merge.log" 2>&1
check "the merge ran" "[ $? -eq 0 ] && [ -s out/big/all/summary.json ]" || tail -20 "$work/merge.log"
gearsim perturb configs/nominal.yaml --cases 4 --jobs 2 --out whole > /dev/null 2>&1
check_same_as_whole out/big/all whole
echo "parallel (README): $passed passed, $fail failed"
[ "$fail" -eq 0 ]
