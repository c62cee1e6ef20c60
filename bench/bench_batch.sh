#!/usr/bin/env bash
# Perturbation batch scaling: wall time of `gearsim perturb` by cases and --jobs, the
# parallel efficiency, and the 100-case batch against its 25 s target. Prints a table.
#   bench/bench_batch.sh [build/release/gearsim] [configs/nominal.yaml]
set -euo pipefail
gearsim="${1:-build/release/gearsim}"
cfg="${2:-configs/nominal.yaml}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT

calc() { awk "BEGIN { print $1 }"; }

wall() {  # cases jobs -> seconds (fresh output folder: no resume)
  local out="$work/c$1_j$2"
  local t0 t1
  t0=$(date +%s.%N)
  "$gearsim" perturb "$cfg" --cases "$1" --jobs "$2" --out "$out" > /dev/null 2>&1
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }'
}

echo "gearsim perturb scaling on $(nproc) cores ($cfg)"
printf "%6s %5s %9s %9s %9s %11s\n" cases jobs wall_s cases_s speedup efficiency
for n in 10 20 40; do
  w1=$(wall "$n" 1)
  w2=$(wall "$n" 2)
  printf "%6d %5d %9.2f %9.2f %9s %11s\n" "$n" 1 "$w1" "$(calc "$n / $w1")" "1.00" "1.00"
  s=$(calc "$w1 / $w2")
  printf "%6d %5d %9.2f %9.2f %9.2f %11.2f\n" "$n" 2 "$w2" "$(calc "$n / $w2")" "$s" "$(calc "$s / 2")"
done
w=$(wall 100 2)
printf "%6d %5d %9.2f %9.2f %9s %11s   target <= 25 s\n" 100 2 "$w" "$(calc "100 / $w")" "-" "-"
