#!/usr/bin/env bash
# The README's Slurm job array on a real one-node Slurm: a munge key and a slurm.conf for
# this host in a temporary folder, munged, slurmctld and slurmd started as children, the
# README's array script (4 cases, 2 array tasks) and its merge job submitted with sbatch,
# and the merged batch compared with a whole run: cases.csv byte for byte, summary.json in
# everything but the invocation; then the README's sensitivity array, one task killed and
# resubmitted, merged to one run's samples.csv and indices.csv. Skipped (exit 77) where the Slurm and munge daemons are
# not installed (.ci/run installs Debian's slurmctld, slurmd, slurm-client and munge).
set -u
gearsim="$1"; src="$2"
# shellcheck source=same_as_whole.sh
source "$(dirname "$0")/same_as_whole.sh"
for tool in munged slurmctld slurmd sbatch squeue sinfo python3; do
  command -v "$tool" > /dev/null || { echo "slurm: $tool not installed: skipped"; exit 77; }
done
work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  wait 2> /dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail=0; passed=0
check() {  # name, condition
  if eval "$2"; then passed=$((passed + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); return 1; fi
}
die() { echo "FAIL: $1"; tail -20 "$work"/log/* 2> /dev/null; exit 1; }

mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log" "$work/jobs"
chmod 0700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 2> /dev/null
chmod 0400 "$work/munge/munge.key"
sock="$work/munge/munge.sock"
munged -F -f --socket="$sock" --key-file="$work/munge/munge.key" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/log/munged.log" --seed-file="$work/munge/seed" > "$work/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || die "munged did not start"

# ports of our own, away from a real Slurm's 6817/6818
port=$((20000 + $$ % 20000))
user="$(id -un)"
host="$(hostname)"
cat > "$work/slurm.conf" << CONF
ClusterName=gearsimtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
SlurmUser=$user
SlurmdUser=$user
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
sleep 1
slurmd -D -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do sinfo -h -o %T 2> /dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %T 2> /dev/null | grep -q idle || die "the Slurm node did not come up"

# the README's array script and merge job, for 4 cases in 2 array tasks, gearsim on PATH
mkdir -p "$work/bin" && ln -s "$(readlink -f "$gearsim")" "$work/bin/gearsim"
export PATH="$work/bin:$PATH"
cd "$work/jobs" || exit 1
mkdir -p configs && cp "$src/configs/nominal.yaml" configs/
awk '/^#!\/bin\/bash$/ {on = 1} on {print} on && /^  --shard/ {exit}' "$src/README.md" |
  sed -e 's/--array=1-50/--array=1-2/' -e 's/--cases 10000/--cases 4/' -e 's|/50"|/2"|' > perturb.sh
check "the README's array script was found" "grep -q 'SBATCH --array=1-2' perturb.sh && grep -q 'shard\$SLURM_ARRAY_TASK_ID' perturb.sh" ||
  { cat perturb.sh; exit 1; }
job="$(sbatch --parsable -o "$work/log/task_%a.out" perturb.sh)"
check "array job submitted" "[ -n '$job' ]"
merge_cmd="$(grep -o "sbatch --dependency=afterok:<jobid> --wrap '.*'" "$src/README.md" | head -1)"
merge_cmd="${merge_cmd/<jobid>/$job}"
merge_job="$(eval "${merge_cmd/sbatch /sbatch --parsable -o $work/log/merge.out }")"
check "merge job submitted" "[ -n '$merge_job' ]"
for _ in $(seq 600); do [ -z "$(squeue -h -j "$job,$merge_job" 2> /dev/null)" ] && break; sleep 0.5; done
check "jobs finished" "[ -z \"\$(squeue -h -j '$job,$merge_job' 2> /dev/null)\" ]"
check "merged summary written" "[ -s out/big/all/summary.json ]" || { tail -20 "$work"/log/*.out; }

# the same batch in one process
gearsim perturb configs/nominal.yaml --cases 4 --jobs 2 --out whole > /dev/null 2>&1
check_same_as_whole out/big/all whole

# the README's sensitivity array (128 base samples, 2 tasks, one job each): task 2 is killed
# while it runs, resubmitted (it resumes from its journal), then the README's merge; the
# merged samples.csv and indices.csv are one run's byte for byte
awk '/^#SBATCH --job-name=gearsim-sobol$/ {on = 1; print "#!/bin/bash"} on {print} on && /--out "out\/sobol/ {exit}' \
  "$src/README.md" | sed -e 's/--array=1-20/--array=1-2/' -e 's/--samples 2048/--samples 128/' \
  -e 's|/20"|/2"|' -e 's/--jobs 2/--jobs 1/' > sobol.sh
check "the README's sensitivity array script was found" "grep -q 'SBATCH --array=1-2' sobol.sh && grep -q 'samples 128' sobol.sh" ||
  { cat sobol.sh; exit 1; }
sjob="$(sbatch --parsable -o "$work/log/sobol_%a.out" sobol.sh)"
check "sensitivity array submitted" "[ -n '$sjob' ]"
# kill task 2 once it has journalled a few rows (320 rows of about 20 ms each: seconds to go)
for _ in $(seq 600); do
  n=$(find out/sobol/shard2/items -name 'item_*.json' 2> /dev/null | wc -l)
  [ "$n" -ge 5 ] && break
  sleep 0.05
done
scancel "${sjob}_2"
for _ in $(seq 600); do [ -z "$(squeue -h -j "$sjob" 2> /dev/null)" ] && break; sleep 0.2; done
killed_rows=$(find out/sobol/shard2/items -name 'item_*.json' | wc -l)
echo "slurm: sensitivity task 2 killed after $killed_rows of its 320 rows"
check "task 2 was killed part way (${killed_rows} of 320 rows, no summary)" \
  "[ '$killed_rows' -ge 5 ] && [ '$killed_rows' -lt 320 ] && [ ! -e out/sobol/shard2/summary.json ]"
rjob="$(sbatch --parsable --array=2 -o "$work/log/sobol_again_%a.out" sobol.sh)"
smerge_cmd="$(grep -o "sbatch --dependency=afterok:<jobid> --wrap 'gearsim merge out/sobol.*'" "$src/README.md" | head -1)"
smerge_cmd="${smerge_cmd/<jobid>/$rjob}"
smerge_job="$(eval "${smerge_cmd/sbatch /sbatch --parsable -o $work/log/sobol_merge.out }")"
for _ in $(seq 900); do [ -z "$(squeue -h -j "$rjob,$smerge_job" 2> /dev/null)" ] && break; sleep 0.5; done
check "the resubmitted task resumed its journal" "grep -q '([1-9][0-9]* resumed)' '$work/log/sobol_again_2.out'" ||
  tail -5 "$work/log/sobol_again_2.out"
check "the sensitivity merge wrote indices.csv" "[ -s out/sobol/all/indices.csv ]" || tail -20 "$work/log/sobol_merge.out"
gearsim sensitivity configs/nominal.yaml --method sobol --samples 128 --jobs 2 \
  --param contact.half_backlash_um=100:200 --param contact.damping_N_s_per_m=3000:7000 \
  --param transmission_error.amplitude_um=15:25 --out sobol_whole > /dev/null 2>&1
for f in samples.csv indices.csv; do
  check "sensitivity: the merged $f equals one run's byte for byte" "cmp -s out/sobol/all/$f sobol_whole/$f"
done
echo "slurm: $passed passed, $fail failed"
[ "$fail" -eq 0 ]
