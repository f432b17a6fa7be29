#!/usr/bin/env bash
# The validator across lab sessions (docs/benchmarks.md, "Validator across lab sessions (anytime
# design)"): runs preylab_bench_anytime and writes the Markdown tables, one CSV row per world,
# campaign and look, one per world, campaign and member, and the log (date, commit, command,
# wall time) to OUT.
# Usage: bench/validation/run_anytime_bench.sh [BUILD_DIR] [OUT] [-- bench options...]
#   (defaults: build/release, /tmp/preylab-bench-anytime; options as --help lists them,
#   e.g. --campaigns 100 --other-campaigns 50 --threads 2)
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/bench_lib.sh
bench_prepare run_anytime_bench preylab_bench_anytime /tmp/preylab-bench-anytime "$@"
bench_run --csv "$out/looks.csv" --members-csv "$out/members.csv" --table "$out/table.md"
echo "end: $(date -u '+%Y-%m-%d %H:%M UTC')" | tee -a "$out/log.txt"
cat "$out/table.md"
