#!/usr/bin/env bash
# The validator's false-alarm rate and power (docs/benchmarks.md, "Validator: false alarms and
# power"): runs preylab_bench_validation and writes the Markdown table, one CSV row per case,
# replicate and N, and the log (command, commit, date, wall time) to OUT.
# Usage: bench/validation/run_validation_bench.sh [BUILD_DIR] [OUT] [-- bench options...]
#   (defaults: build/release, /tmp/preylab-bench-validation; options as --help lists them,
#   e.g. --replicates 20 --threads 2)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
out=${2:-/tmp/preylab-bench-validation}
shift $(( $# >= 2 ? 2 : $# ))
[[ "${1:-}" == "--" ]] && shift
bench="$build/bench/validation/preylab_bench_validation"
if [[ ! -x "$bench" ]]; then
  echo "run_validation_bench: $bench not found; build the target preylab_bench_validation" >&2
  exit 1
fi
mkdir -p "$out"
{
  echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "command: $bench $* --csv $out/verdicts.csv --table $out/table.md"
} | tee "$out/log.txt"
/usr/bin/time -f "wall %e s, user %U s" "$bench" "$@" --csv "$out/verdicts.csv" \
  --table "$out/table.md" 2> "$out/stderr.txt"
tr '\r' '\n' < "$out/stderr.txt" | tail -n 3 | tee -a "$out/log.txt"
cat "$out/table.md"
