#!/usr/bin/env bash
# `preylab validate` on a large study (docs/benchmarks.md, "Validation at scale"): 9 setups x 3
# strategies x 40 sim + 40 emulated lab runs (2160 runs), as issue 9 measured it.
# Usage: bench/validation/run_scale_bench.sh [BUILD_DIR] (default build/release); work files in
# ${WORK:-/tmp/preylab-bench-scale}. REPEAT (default 5) runs per thread count (THREADS, default
# "2 1"); each prints wall, user + sys and the cores used, then min and median per thread count;
# results.json must be the same for every run (checked).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
preylab="$(realpath "$build/app/preylab")"
work=${WORK:-/tmp/preylab-bench-scale}
repeat=${REPEAT:-5}
threads=${THREADS:-"2 1"}
rm -rf "$work" && mkdir -p "$work"
export QT_QPA_PLATFORM=offscreen

echo "== study: preylab simulate --runs 40 --emit both (default sizes, probabilities, seed 1)"
"$preylab" simulate --runs 40 --emit both --out "$work/X" --quiet > /dev/null
manifests=()
for m in "$work"/X/lab/*/session.toml; do manifests+=(--manifest "$m"); done
# --lenient: the emulated downloads lose records on purpose (the lab profile); strict import
# refuses their warnings.
"$preylab" import --lenient --study "$work/big.db" "$work/X/sim" "${manifests[@]}" 2> /dev/null |
  tail -n 1
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for t in $threads; do
  : > "$work/walls-$t.txt"
  for run in $(seq 1 "$repeat"); do
    # A fresh copy per run: validate records its look in the study, and the next run would be
    # look 2 (nothing new: the same verdicts, but results.json lists the recorded look).
    cp "$work/big.db" "$work/run.db"
    /usr/bin/time -f "%e %U %S" -o "$work/time.txt" "$preylab" validate --study "$work/run.db" \
      --out "$work/out-$t-$run" --seed 1 --quiet --threads "$t" > /dev/null
    read -r wall user sys < "$work/time.txt"
    echo "$wall" >> "$work/walls-$t.txt"
    awk -v t="$t" -v w="$wall" -v u="$user" -v s="$sys" 'BEGIN {
      printf "validate --threads %s: wall %.2f s, user+sys %.2f s, cores %.2f\n", t, w, u + s,
        (u + s) / w }'
    # Results do not depend on the thread count: every results.json equals the first one.
    cmp "$work/out-$t-$run/results.json" "$work/out-${threads%% *}-1/results.json"
  done
  sort -n "$work/walls-$t.txt" | awk -v t="$t" '{ w[NR] = $1 } END {
    printf "--threads %s: min %.2f s, median %.2f s over %d runs\n", t, w[1],
      (NR % 2 ? w[(NR + 1) / 2] : (w[NR / 2] + w[NR / 2 + 1]) / 2), NR }'
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
