#!/usr/bin/env bash
# `simulate` and `calibrate --executor slurm` on a real single-node Slurm started by
# scripts/local-slurm.sh: outputs identical to a local run (files and study content hash), a
# failed array task reported with its id and log, and a rerun resubmitting only that shard.
# Skips (exit 77) with the reason only where Slurm cannot start (not root, packages missing,
# daemons refusing to start).
# Usage: slurm_test.sh PREYLAB SOURCE_DIR
set -euo pipefail
preylab=$1
source_dir=$2
if [[ $(id -u) -ne 0 ]]; then
  echo "SKIP: Slurm cannot start here: scripts/local-slurm.sh needs root" >&2
  exit 77
fi
if ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  echo "SKIP: Slurm cannot start here: slurm-wlm and munge are not installed (scripts/install-deps.sh)" >&2
  exit 77
fi
if ! out=$(bash "$source_dir/scripts/local-slurm.sh" 2>&1); then
  echo "SKIP: Slurm cannot start here: $out" >&2
  exit 77
fi
echo "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() {
  echo "FAIL: $*" >&2
  tail -n 5 "$work"/*/slurm/logs/*.log >&2 2>/dev/null || true # what the tasks said
  exit 1
}
source "$source_dir/tests/support/test_lib.sh"

design=(--sizes 2,4 --prey-probabilities 0.01 --runs 4 --seed 3 --duration 1200 --emit both)

# 1. simulate: local vs Slurm, same files and same study.
"$preylab" simulate "${design[@]}" --out local --summary local.csv --quiet
"$preylab" simulate "${design[@]}" --out slurm --summary slurm.csv --executor slurm \
  --slurm-tasks 3 --slurm-time 0:10:00 --slurm-args "--job-name=preylab-test" 2>slurm.log ||
  fail "simulate --executor slurm: exit $?: $(cat slurm.log)"
grep -q 'tasks finished' slurm.log || fail "no progress shown: $(cat slurm.log)"
ls slurm/slurm/simulate-3.sh >/dev/null || fail "no batch script under OUT/slurm/"
grep -q -- '--array' slurm/slurm/simulate-3.sh && fail "the array range belongs on the sbatch command line"
cmp local.csv slurm.csv || fail "summary differs"
diff -r --exclude=slurm local slurm || fail "outputs differ"
"$preylab" import --lenient --study local.db local >/dev/null 2>&1
"$preylab" import --lenient --study slurm.db slurm/sim slurm/lab >/dev/null 2>&1
h1=$("$preylab" ls --study local.db | grep 'content hash')
h2=$("$preylab" ls --study slurm.db | grep 'content hash')
[[ "$h1" == "$h2" ]] || fail "study hashes differ: $h1 / $h2"

# 2. A failing task: a folder where shard 2's last sim log must go makes it fail.
#    Which block lands in which shard: every 3rd block (sim/campaign.hpp, shard_tasks).
"$preylab" simulate "${design[@]}" --out broken --shard 2/3 --quiet --summary /dev/null
victim=$(cd broken && find sim -name '*.simlog' | sort | tail -1)
rm -rf broken
mkdir -p "broken/$victim/blocker"
set +e
"$preylab" simulate "${design[@]}" --out broken --summary broken.csv --executor slurm \
  --slurm-tasks 3 --quiet 2>broken.log
code=$?
set -e
[[ $code -eq 3 ]] || fail "failed task: exit $code, expected 3: $(cat broken.log)"
grep -q 'task 2 of job [0-9]* failed (exit code 3); log: .*broken/slurm/logs/simulate-3-2.log' \
  broken.log || fail "failed task not reported with id and log: $(cat broken.log)"
# Only that task: the others share instance files with it and must not trip over its writes.
[[ $(grep -c 'task [0-9]* of job [0-9]* failed' broken.log) -eq 1 ]] ||
  fail "tasks other than 2 failed: $(cat broken.log)"
[[ -s broken/slurm/logs/simulate-3-2.log ]] || fail "the failed task's log is empty"
rm -rf "broken/$victim"
"$preylab" simulate "${design[@]}" --out broken --summary broken.csv --executor slurm \
  --slurm-tasks 3 2>rerun.log
grep -q '1 of 3 tasks submitted' rerun.log || fail "rerun did not resubmit only the failed shard: $(cat rerun.log)"
# As after any resumed run, outputs of the failed attempt count as "reused" and reused emulated
# runs are not re-read into the summary (docs/simulator.md); the sim rows must agree.
cmp <(grep '^sim' local.csv | cut -d, -f1-8,10-) <(grep '^sim' broken.csv | cut -d, -f1-8,10-) ||
  fail "summary differs after the rerun"
diff -r --exclude=slurm local broken || fail "outputs differ after the rerun"

# 3. calibrate: local vs Slurm, same posterior.
# Interrupted while waiting (SIGTERM here: a background job of a script ignores SIGINT, and the
# command keeps an ignored signal ignored; Ctrl-C on a terminal is SIGINT, handled the same way):
# the array is cancelled (scancel), the command exits 128 + the signal, and a rerun resubmits the unfinished
# tasks. --begin keeps the array pending, so the signal always arrives during the wait.
"$preylab" simulate "${design[@]}" --out interrupted --summary /dev/null --executor slurm \
  --slurm-tasks 3 --slurm-args "--begin=now+120 --job-name=preylab-interrupt" 2>interrupt.log &
pid=$!
for _ in $(seq 100); do
  squeue -h -n preylab-interrupt -o '%i' | grep -q . && break
  sleep 0.1
done
job=$(squeue -h -n preylab-interrupt -o '%F' | head -1)
[[ -n $job ]] || fail "the array to interrupt never showed in squeue: $(cat interrupt.log)"
sleep 0.3
kill -TERM "$pid"
set +e
wait "$pid"
code=$?
set -e
[[ $code -eq 143 ]] || fail "interrupted simulate: exit $code, expected 143 (128 + SIGTERM): $(cat interrupt.log)"
grep -q "interrupted: cancelled Slurm job $job (scancel)" interrupt.log ||
  fail "the interrupt does not say the job was cancelled: $(cat interrupt.log)"
for _ in $(seq 50); do
  squeue -h -j "$job" -t PENDING,RUNNING -o '%i' 2>/dev/null | grep -q . || break
  sleep 0.1
done
squeue -h -j "$job" -t PENDING,RUNNING -o '%i' 2>/dev/null | grep -q . &&
  fail "job $job still queued after the interrupt"
"$preylab" simulate "${design[@]}" --out interrupted --summary interrupted.csv --executor slurm \
  --slurm-tasks 3 2>interrupt-rerun.log
grep -q '3 of 3 tasks submitted' interrupt-rerun.log ||
  fail "the rerun after the interrupt did not submit the 3 tasks: $(cat interrupt-rerun.log)"
diff -r --exclude=slurm local interrupted || fail "outputs differ after an interrupted run"

tiny_targets 2 1 >targets.toml
printf '[carry_speed_cm_s]\nlow = 0.7\nhigh = 1.3\n[prey_sensor_miss]\nlow = 0.1\nhigh = 0.5\n' >space.toml
cal=(calibrate --targets targets.toml --space space.toml --population 4 --generations 2 --seed 2 --quiet)
"$preylab" "${cal[@]}" --out cal-local >cal-local.csv
"$preylab" "${cal[@]}" --out cal-slurm --executor slurm --slurm-tasks 2 >cal-slurm.csv
for f in posterior.csv chosen.toml heldout.csv; do
  cmp "cal-local/$f" "cal-slurm/$f" || fail "calibrate: $f differs between local and Slurm"
done
ls cal-slurm/slurm/g00-b000.sh >/dev/null || fail "calibrate: no batch script under OUT/slurm/"
echo "slurm: ok"
