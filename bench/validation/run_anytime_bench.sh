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
build=${1:-build/release}
out=${2:-/tmp/preylab-bench-anytime}
shift $(( $# >= 2 ? 2 : $# ))
[[ "${1:-}" == "--" ]] && shift
bench="$build/bench/validation/preylab_bench_anytime"
if [[ ! -x "$bench" ]]; then
  echo "run_anytime_bench: $bench not found; build the target preylab_bench_anytime" >&2
  exit 1
fi
mkdir -p "$out"
dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | wc -l || echo 0)
{
  echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)" \
    "($dirty tracked files modified in the work tree)"
  echo "command: $bench $* --csv $out/looks.csv --members-csv $out/members.csv" \
    "--table $out/table.md"
} | tee "$out/log.txt"
/usr/bin/time -f "wall %e s, user %U s" "$bench" "$@" --csv "$out/looks.csv" \
  --members-csv "$out/members.csv" --table "$out/table.md" 2> "$out/stderr.txt"
tr '\r' '\n' < "$out/stderr.txt" | tail -n 3 | tee -a "$out/log.txt"
echo "end: $(date -u '+%Y-%m-%d %H:%M UTC')" | tee -a "$out/log.txt"
cat "$out/table.md"
