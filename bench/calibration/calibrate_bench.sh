#!/usr/bin/env bash
# Benchmarks of issue "calibrate" (results in docs/benchmarks.md; a benchmark, not a test):
#   1. a calibration of the parameters of sim/targets/space-default.toml (9) against
#      sim/targets/thesis-sim.toml (target: <= 10 min on 2 cores), with simulated runs per
#      second, ESS and acceptance per generation from its generations.csv (KERNEL=name runs it
#      with --kernel name, e.g. KERNEL=silverman-n for the previous kernel);
#   2. the Slurm overhead: the same small campaign locally and as a job array
#      (needs scripts/local-slurm.sh; skipped without sbatch).
# Usage: bench/calibration/calibrate_bench.sh PREYLAB [OUT_DIR] [all|calibration|slurm]
set -euo pipefail
preylab=$1
# A relative path to the binary would break once the script has changed to OUT.
if [[ $preylab == */* ]]; then preylab="$(cd "$(dirname "$preylab")" && pwd)/$(basename "$preylab")"; fi
out=${2:-$(mktemp -d)}
part=${3:-all}
here=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
cd "$out"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"

if [[ $part != slurm ]]; then
  start=$(date +%s.%N)
  "$preylab" calibrate --targets "$here/sim/targets/thesis-sim.toml" \
    --space "$here/sim/targets/space-default.toml" --out bench-cal --seed 101 \
    --population 16 --generations 4 --runs-per-cell 4 --held-out-seeds 1 --threads 2 \
    ${KERNEL:+--kernel "$KERNEL"} >/dev/null
  end=$(date +%s.%N)
  echo "calibration: $(echo "$end - $start" | bc) s wall ($(grep -c "^\[" "$here/sim/targets/space-default.toml") parameters, population 16, 4 generations, 4 runs per cell, 1 held-out seed, kernel ${KERNEL:-default})"
  echo "per generation (generation, epsilon, evaluated, acceptance, ess, min_distance, median_distance, wall_s, runs_per_s):"
  cut -d, -f1,2,3,5,6,7,8,9,10 bench-cal/generations.csv
fi

if [[ $part == calibration ]]; then
  :
elif command -v sbatch >/dev/null && sinfo -h >/dev/null 2>&1; then
  design=(--sizes 2,4,6 --prey-probabilities 0.01 --runs 8 --seed 5 --emit sim --quiet)
  for i in 1 2 3; do
    rm -rf l s
    a=$(date +%s.%N); "$preylab" simulate "${design[@]}" --threads 2 --out l --summary /dev/null; b=$(date +%s.%N)
    "$preylab" simulate "${design[@]}" --out s --summary /dev/null --executor slurm --slurm-tasks 2; c=$(date +%s.%N)
    echo "slurm overhead run $i: local $(echo "$b - $a" | bc) s, slurm (2 tasks) $(echo "$c - $b" | bc) s"
  done
else
  echo "slurm overhead: skipped (no running Slurm; start one with scripts/local-slurm.sh)"
fi
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
