#!/usr/bin/env bash
# End-to-end timings of `preylab analyze` / `preylab validate` and the R peer (docs/benchmarks.md).
# Usage: bench/analysis/run_bench.sh [BUILD_DIR] (default build/release); needs Rscript + coin
# (scripts/install-deps.sh --with-peers). Work files go to ${WORK:-/tmp/preylab-bench-analysis}.
# REPEAT (default 3) rounds, each timing `analyze` and then the R peer on the same 1080 runs, so
# both see the same machine load; every round prints wall, user + sys and the cores used
# ((user + sys) / wall), and the R / preylab ratio of that round.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
preylab="$build/app/preylab"
work=${WORK:-/tmp/preylab-bench-analysis}
repeat=${REPEAT:-3}
rm -rf "$work" && mkdir -p "$work"
export QT_QPA_PLATFORM=offscreen

# timed NAME CMD...: runs CMD, prints "NAME: wall W s, user+sys C s, cores C/W" and sets $wall.
timed() {
  local name=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$work/time.txt" "$@" > /dev/null
  read -r wall user sys < "$work/time.txt"
  awk -v n="$name" -v w="$wall" -v u="$user" -v s="$sys" \
    'BEGIN { printf "%s: wall %.2f s, user+sys %.2f s, cores %.2f\n", n, w, u + s, (u + s) / w }'
}

echo "== 1080-run study: 3 sizes x 3 prey probabilities x 3 strategies x 40 runs (simulated)"
"$preylab" simulate --sizes 2,4,6 --prey-probabilities 0.005,0.01,0.02 --runs 40 --seed 1 \
  --out "$work/campaign" --quiet > /dev/null
"$preylab" import --study "$work/big.db" "$work/campaign" > /dev/null
"$preylab" import --study "$work/sample.db" sample_logs/ > /dev/null
# The R peer reads the per-run metrics preylab writes and the per-robot table.
"$preylab" analyze --study "$work/big.db" --out "$work/analyze" --resamples 100000 --seed 1 \
  > /dev/null
"$preylab" export --study "$work/big.db" --table robots --out "$work/robots.csv" > /dev/null
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for round in $(seq 1 "$repeat"); do
  echo "== round $round"
  timed "preylab analyze (B = 1e5, all figures)" "$preylab" analyze --study "$work/big.db" \
    --out "$work/analyze-$round" --resamples 100000 --seed 1
  preylab_wall=$wall
  timed "GNU R peer (B = 1e5)" Rscript bench/analysis/peer_analysis.R \
    "$work/analyze/tables/run_metrics.csv" "$work/robots.csv" "$work/r-out" 100000
  awk -v r="$wall" -v p="$preylab_wall" 'BEGIN { printf "ratio R / preylab: %.1f\n", r / p }'
  timed "preylab validate sample_logs/" "$preylab" validate --study "$work/sample.db" \
    --out "$work/validate-$round" --seed 1 --quiet
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
