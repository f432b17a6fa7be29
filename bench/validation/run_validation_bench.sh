#!/usr/bin/env bash
# The validator's false-alarm rate and power (docs/benchmarks.md, "Validator: false alarms and
# power"): runs preylab_bench_validation and writes the Markdown table, one CSV row per case,
# replicate and N, and the log (command, commit, date, wall time) to OUT.
# Usage: bench/validation/run_validation_bench.sh [BUILD_DIR] [OUT] [-- bench options...]
#   (defaults: build/release, /tmp/preylab-bench-validation; options as --help lists them,
#   e.g. --replicates 20 --threads 2)
set -euo pipefail
cd "$(dirname "$0")/../.."
source bench/bench_lib.sh
bench_prepare run_validation_bench preylab_bench_validation /tmp/preylab-bench-validation "$@"
bench_run --csv "$out/verdicts.csv" --table "$out/table.md"
cat "$out/table.md"
