#!/usr/bin/env bash
# Times `preylab import` of N synthetic simulator logs into a fresh study, then a re-import
# (every run unchanged). Usage: bench/store/run_import_bench.sh BUILD_DIR [N] [WORK_DIR]
set -euo pipefail
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
build="${1:?usage: run_import_bench.sh BUILD_DIR [N] [WORK_DIR]}"
count="${2:-10000}"
work="${3:-$(mktemp -d /tmp/preylab-import-bench.XXXXXX)}"
rm -rf "$work/data" "$work/study.db"*
"$build/bench/store/generate_simlogs" "$work/data" "$count"
du -sh "$work/data" | sed 's/^/input size: /'
timing() {  # the import's own split: reading+parsing vs. the store transaction
  python3 -c 'import json,sys; d=json.load(sys.stdin); t=d["timing_s"]; print("  added %d, unchanged %d; read+parse %.2f s, store %.2f s" % (d["runs_added"], d["runs_unchanged"], t["read_and_parse"], t["store"]))'
}
timed_import() {  # LABEL NAME: imports the data into the study, its JSON in NAME.json
  local start end
  start=$(date +%s.%N)
  /usr/bin/time -f "  wall %e s, cpu user %U s + sys %S s, max RSS %M KiB" \
    "$build/app/preylab" import --study "$work/study.db" "$work/data" --json > "$work/$2.json"
  end=$(date +%s.%N)
  echo "$1: $(echo "$end - $start" | bc) s"
  timing < "$work/$2.json"
}
timed_import "first import" first
timed_import "re-import (all unchanged)" again
ls -l "$work/study.db" | awk '{print "study size: " $5 " bytes"}'
rm -rf "$work"
