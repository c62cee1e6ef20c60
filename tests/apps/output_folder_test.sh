#!/usr/bin/env bash
# No user data lost through --out: a folder of someone else's files is refused untouched, a
# refused batch leaves its folder as it was, every command takes the folder lock and refuses
# another command's folder, a kill's staging is reaped and Ctrl-C removes its own, and
# folders that cannot be swapped are refused before anything is simulated. Also: standard
# output that cannot be written is exit 4.
set -u
gearsim="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fail=0; passed=0
check() {  # name, condition
  if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); fi
}
# a folder's content, names and bytes, as one checksum
digest() { (cd "$1" && find . -type f ! -name .lock -print0 | sort -z | xargs -0 sha256sum | sha256sum); }
nominal="$src/configs/nominal.yaml"
# a config whose every trial fails at its first step (exit 3 when simulated): a refusal with
# exit 2 under it shows the folder was checked before anything was simulated, with no clock
unrunnable=(--set numerics.max_steps=1)


# A1: a folder of files no gearsim wrote: refused (exit 2), untouched, by every command
mkdir -p "$work/thesis/sub"
echo '\chapter{one}' > "$work/thesis/thesis.tex"; echo 1,2 > "$work/thesis/sub/data.csv"
before=$(digest "$work/thesis")
printf 'parameters:\n  - {key: contact.damping_N_s_per_m, min: 3000, max: 9000}\ntargets:\n  - {metric: dte_ac_rms_um, value: 19}\n' > "$work/t.yaml"
for cmd in "run $nominal --trials 0" "ablate $nominal" "compare $nominal" "perturb $nominal --cases 1 --trials 0" \
           "sweep $nominal --values contact.damping_N_s_per_m=4000" "calibrate $nominal --targets $work/t.yaml" \
           "merge $work/thesis"; do
  name=${cmd%% *}
  extra=("${unrunnable[@]}")
  [ "$name" = merge ] && extra=()
  # shellcheck disable=SC2086
  "$gearsim" $cmd "${extra[@]}" --out "$work/thesis" > /dev/null 2> "$work/a1.err"
  code=$?
  check "$name refuses a folder of other files before simulating (exit 2, not 3; got $code)" "[ $code -eq 2 ]"
  check "$name leaves it untouched" "[ \"\$(digest '$work/thesis')\" = '$before' ] && [ ! -e '$work/thesis/.lock' ]"
done
"$gearsim" run "$nominal" --trials 0 --out "$work/thesis" > /dev/null 2> "$work/a1.err"
check "the refusal names a file and --force" "grep -q 'thesis.tex' '$work/a1.err' && grep -q -- '--force' '$work/a1.err'"
"$gearsim" run "$nominal" --trials 0 --out "$work/thesis" --force > /dev/null 2>&1
check "--force replaces it" "[ \$? -eq 0 ] && [ -s '$work/thesis/summary.json' ] && [ ! -e '$work/thesis/thesis.tex' ]"
# a run output is replaced by the next run; a file the user put in it stops the next one
"$gearsim" run "$nominal" --trials 0 --out "$work/thesis" > /dev/null 2>&1
check "a run's own folder is replaced" "[ \$? -eq 0 ]"
echo notes > "$work/thesis/notes.md"
"$gearsim" run "$nominal" --trials 0 --out "$work/thesis" > /dev/null 2> "$work/a1b.err"
check "a user's file in a run folder is refused by name" "[ \$? -eq 2 ] && grep -q notes.md '$work/a1b.err' && [ -e '$work/thesis/notes.md' ]"

# A2: a finished batch asked for another seed: exit 2 and its summary.json stays
"$gearsim" perturb "$nominal" --cases 2 --trials 0 --jobs 1 --out "$work/batch" > /dev/null 2>&1
check "a perturb batch finishes" "[ \$? -eq 0 ] && [ -s '$work/batch/summary.json' ]"
before=$(digest "$work/batch")
"$gearsim" perturb "$nominal" --cases 2 --trials 0 --jobs 1 --seed 9 --out "$work/batch" > /dev/null 2> "$work/a2.err"
check "another seed into a finished batch: exit 2" "[ \$? -eq 2 ] && grep -q 'another batch' '$work/a2.err'"
check "and the folder is as it was (summary.json kept)" "[ \"\$(digest '$work/batch')\" = '$before' ]"
"$gearsim" sweep "$nominal" --values contact.damping_N_s_per_m=4000,5000 --jobs 1 --out "$work/sweep" > /dev/null 2>&1
check "a sweep finishes" "[ \$? -eq 0 ] && [ -s '$work/sweep/summary.json' ]"
before=$(digest "$work/sweep")
"$gearsim" sweep "$nominal" --values contact.damping_N_s_per_m=4100,5000 --jobs 1 --out "$work/sweep" > /dev/null 2>&1
check "another sweep into a finished sweep: exit 2, folder as it was" "[ \$? -eq 2 ] && [ \"\$(digest '$work/sweep')\" = '$before' ]"
"$gearsim" perturb "$nominal" --cases 2 --trials 0 --jobs 1 --seed 9 --out "$work/batch" --force > /dev/null 2>&1
check "--force starts another batch afresh" "[ \$? -eq 0 ] && grep -q '\"seed\": 9' '$work/batch/summary.json'"

# A3: batch kinds do not mix; a folder in use is refused to every command, --force or not
"$gearsim" perturb "$nominal" --cases 1 --trials 0 --out "$work/sweep" > /dev/null 2> "$work/a3.err"
check "perturb into a sweep folder: exit 2" "[ \$? -eq 2 ] && grep -q 'gearsim sweep' '$work/a3.err'"
"$gearsim" sweep "$nominal" --values contact.damping_N_s_per_m=4000 --out "$work/batch" > /dev/null 2>&1
check "sweep into a perturb folder: exit 2" "[ \$? -eq 2 ]"
check "both folders untouched" "[ \"\$(digest '$work/sweep')\" = '$before' ]"
before=$(digest "$work/batch")
(flock -x 9; sleep 3) 9> "$work/batch/.lock" &
holder=$!
sleep 0.3
"$gearsim" run "$nominal" --trials 0 --force --out "$work/batch" > /dev/null 2> "$work/a3b.err"
check "run --force on a folder in use: exit 2" "[ \$? -eq 2 ] && grep -q 'in use' '$work/a3b.err'"
"$gearsim" perturb "$nominal" --cases 2 --trials 0 --out "$work/batch" > /dev/null 2>&1
check "perturb on a folder in use: exit 2" "[ \$? -eq 2 ]"
kill "$holder" 2> /dev/null; wait "$holder" 2> /dev/null

# A4: a dead gearsim's staging goes; Ctrl-C removes its own
sh -c 'exit 0' & deadpid=$!; wait "$deadpid"
mkdir -p "$work/runs/.r.tmp$deadpid" "$work/runs/.r.old$deadpid"
echo '{"written_by": "gearsim", "command": "run", "files": []}' > "$work/runs/.r.tmp$deadpid/.gearsim"
"$gearsim" run "$nominal" --trials 0 --out "$work/runs/r" > /dev/null 2>&1
check "a dead pid's staging is removed" "[ ! -e '$work/runs/.r.tmp$deadpid' ] && [ ! -e '$work/runs/.r.old$deadpid' ]"
set -m  # job control: a background job keeps SIGINT (a script's would ignore it, and gearsim honours that)
"$gearsim" run "$nominal" --set task.horizon_s=60 --trials 0 --out "$work/runs/int" > /dev/null 2>&1 &
pid=$!
set +m
for _ in $(seq 1 200); do [ -e "$work/runs/.int.tmp$pid" ] && break; sleep 0.02; done
sleep 0.3
kill -INT "$pid"; wait "$pid"; code=$?
check "Ctrl-C: exit 130" "[ $code -eq 130 ]"
check "Ctrl-C removes its staging and the folder it made" "[ -z \"\$(ls -A '$work/runs' | grep int)\" ]"
"$gearsim" run "$nominal" --set task.horizon_s=60 --trials 0 --out "$work/runs/term" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do [ -e "$work/runs/.term.tmp$pid" ] && break; sleep 0.02; done
kill -TERM "$pid"; wait "$pid"; code=$?
check "SIGTERM: exit 143, its staging removed" "[ $code -eq 143 ] && [ -z \"\$(ls -A '$work/runs' | grep term)\" ]"
# nohup's ignored SIGHUP stays ignored
nohup "$gearsim" run "$nominal" --trials 0 --out "$work/runs/hup" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do [ -e "$work/runs/.hup.tmp$pid" ] && break; sleep 0.02; done
kill -HUP "$pid" 2> /dev/null; wait "$pid"; code=$?
check "under nohup, SIGHUP is ignored: the run finishes (exit 0)" "[ $code -eq 0 ] && [ -s '$work/runs/hup/summary.json' ]"

# A5: folders that cannot be swapped, refused before simulating
mkdir -p "$work/here/deeper"
for out in . ./ .. "$work/here"; do
  (cd "$work/here/deeper" && "$gearsim" run "$nominal" "${unrunnable[@]}" --out "$out" > /dev/null 2> "$work/a5.err")
  code=$?
  check "--out $out (the current folder or one that holds it): exit 2 before simulating (got $code)" \
    "[ $code -eq 2 ] && grep -q 'current folder' '$work/a5.err'"
done
"$gearsim" run "$nominal" --out /proc --force > /dev/null 2> "$work/a5.err"
check "--out a mount point: exit 2" "[ \$? -eq 2 ] && grep -q 'mount point' '$work/a5.err'"

# C4: standard output that cannot be written is exit 4, not 0
for args in "config" "keys" "keys --schema" "run $nominal --trials 0 --out $work/full"; do
  # shellcheck disable=SC2086
  "$gearsim" $args > /dev/full 2> "$work/c4.err"
  check "gearsim $args > /dev/full: exit 4" "[ \$? -eq 4 ] && grep -q 'standard output' '$work/c4.err'"
done

echo "output folders: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
