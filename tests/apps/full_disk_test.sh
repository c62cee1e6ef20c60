#!/usr/bin/env bash
# A full disk: every command that writes ends with exit 4 naming the path and why, leaves no
# staging or partial file, and never crashes (trace.h5 used to segfault in HDF5's library
# end, exit 139). Needs a small tmpfs: mounted here when this process may (root, a mount
# namespace that allows it); skipped with the reason otherwise (exit 77).
set -u
gearsim="$1"; src="$2"
work="$(mktemp -d)"
mnt="$work/small"
mkdir -p "$mnt"
if ! mount -t tmpfs -o size=2m tmpfs "$mnt" 2> "$work/mount.err"; then
  echo "full_disk: skipped: cannot mount a 2 MiB tmpfs here ($(head -1 "$work/mount.err")); run as root on a" \
       "machine that allows mounts: ctest -R full_disk"
  rm -rf "$work"
  exit 77
fi
trap 'umount "$mnt" 2> /dev/null; rm -rf "$work"' EXIT
fail=0; passed=0
check() {  # name, condition
  if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); fi
}
nominal="$src/configs/nominal.yaml"
leftovers() { find "$mnt" -mindepth 1 \( -name '.*tmp*' -o -name '*.tmp*' -o -size 0 \) -print; }

# the nominal trace.h5 cannot fit (a run's 3 trials: about 3.4 MB compressed)
for cmd in "run $nominal --trials 2" "ablate $nominal" "perturb $nominal --cases 2 --trials 1 --save-traces --jobs 1"; do
  name=${cmd%% *}
  # shellcheck disable=SC2086
  "$gearsim" $cmd --out "$mnt/$name" > /dev/null 2> "$work/$name.err"
  code=$?
  check "$name on a full disk: exit 4, not a crash (got $code)" "[ $code -eq 4 ]"
  check "$name names the path and the cause" "grep -q \"$mnt\" '$work/$name.err' && grep -q 'No space left on device' '$work/$name.err'"
  check "$name leaves no staging or partial file" "[ -z \"\$(leftovers)\" ] && [ ! -e '$mnt/$name/trace.h5' ] && [ ! -e '$mnt/$name/summary.json' ]"
  rm -rf "$mnt/$name"
done

# a sweep whose journal fits but whose summary does not: exit 4, the journal kept for a resume
# exactly 20 KiB free: the lock, the mark and two journal entries fit (4 KiB pages), the summary not
dd if=/dev/zero of="$mnt/reserve" bs=1k count=20 2> /dev/null
dd if=/dev/zero of="$mnt/fill" bs=1k 2> /dev/null
rm -f "$mnt/reserve"
"$gearsim" sweep "$nominal" --values contact.damping_N_s_per_m=4000,5000 --jobs 1 --out "$mnt/sweep" > /dev/null 2> "$work/sweep.err"
code=$?
check "sweep on a full disk: exit 4 (got $code)" "[ $code -eq 4 ] && grep -q 'No space left on device' '$work/sweep.err'"
check "sweep leaves no 0-byte or staged file, and no summary" "[ -z \"\$(leftovers)\" ] && [ ! -e '$mnt/sweep/summary.json' ]"
rm -f "$mnt/fill"

# standard output to a full disk: exit 4 (a cut file is the shell's, but the exit says so)
dd if=/dev/zero of="$mnt/fill" bs=1k 2> /dev/null
"$gearsim" config > "$mnt/my.yaml" 2> "$work/config.err"
code=$?
check "gearsim config > full disk: exit 4 (got $code)" "[ $code -eq 4 ] && grep -q 'standard output' '$work/config.err'"

echo "full_disk: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
