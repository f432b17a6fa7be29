#!/usr/bin/env bash
# End-to-end timings of `preylab analyze` / `preylab validate` and the R peer (docs/benchmarks.md).
# Usage: bench/analysis/run_bench.sh [BUILD_DIR] (default build/release); needs Rscript + coin
# (scripts/install-deps.sh --with-peers). Work files go to ${WORK:-/tmp/preylab-bench-analysis}.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
preylab="$build/app/preylab"
work=${WORK:-/tmp/preylab-bench-analysis}
rm -rf "$work" && mkdir -p "$work"
export QT_QPA_PLATFORM=offscreen

echo "== 1080-run study: 3 sizes x 3 prey probabilities x 3 strategies x 40 runs (simulated)"
"$preylab" simulate --sizes 2,4,6 --prey-probabilities 0.005,0.01,0.02 --runs 40 --seed 1 \
  --out "$work/campaign" --quiet > /dev/null
"$preylab" import --study "$work/big.db" "$work/campaign" > /dev/null
echo "== preylab analyze, B = 1e5 per pairwise test, all figures (SVG + PNG)"
/usr/bin/time -f "wall %e s, max RSS %M KiB" "$preylab" analyze --study "$work/big.db" \
  --out "$work/analyze" --resamples 100000 --seed 1 > /dev/null

echo "== preylab validate on sample_logs/"
"$preylab" import --study "$work/sample.db" sample_logs/ > /dev/null
/usr/bin/time -f "wall %e s, max RSS %M KiB" "$preylab" validate --study "$work/sample.db" \
  --out "$work/validate" --seed 1 > /dev/null

echo "== GNU R peer on the same 1080 runs (reads the per-run and per-robot CSVs), B = 1e5"
"$preylab" export --study "$work/big.db" --table robots --out "$work/robots.csv" > /dev/null
/usr/bin/time -f "wall %e s, max RSS %M KiB" Rscript bench/analysis/peer_analysis.R \
  "$work/analyze/tables/run_metrics.csv" "$work/robots.csv" "$work/r-out" 100000 > /dev/null
