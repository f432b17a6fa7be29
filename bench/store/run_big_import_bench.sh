#!/usr/bin/env bash
# Times `preylab import` of one large simulator log (and its instance) into a fresh study:
# wall time, throughput, peak RSS and RSS / input size (issue 11 targets: >= 30 MB/s,
# <= 3x the input). Usage: bench/store/run_big_import_bench.sh BUILD_DIR [MB] [RUNS] [WORK_DIR]
set -euo pipefail
build="${1:?usage: run_big_import_bench.sh BUILD_DIR [MB] [RUNS] [WORK_DIR]}"
megabytes="${2:-200}"
runs="${3:-3}"
work="${4:-$(mktemp -d /tmp/preylab-big-import.XXXXXX)}"
"$build/bench/store/generate_simlogs" --big "$work" "$megabytes"
bytes=$(stat -c %s "$work/big.simlog")
for run in $(seq "$runs"); do
  rm -f "$work/s.db"*
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%e %U %S %M" -o "$work/time.txt" \
    "$build/app/preylab" import --study "$work/s.db" "$work/big.simlog" "$work/big.inst" --json \
    > "$work/out.json"
  read -r wall user sys rss_kib < "$work/time.txt"
  python3 - "$wall" "$user" "$sys" "$rss_kib" "$bytes" "$load" "$run" "$work/out.json" <<'PY'
import json, sys
wall, user, sys_s, rss_kib, size, load, run, out = sys.argv[1:]
wall, user, sys_s, rss, size = float(wall), float(user), float(sys_s), int(rss_kib) * 1024, int(size)
t = json.load(open(out))["timing_s"]
print(f"run {run} (load {load}): wall {wall:.2f} s, cpu {user + sys_s:.2f} s ({user:.2f} + {sys_s:.2f}), "
      f"read+parse {t['read_and_parse']:.2f} s, store {t['store']:.2f} s, "
      f"{size / 1e6 / wall:.1f} MB/s wall, {size / 1e6 / (user + sys_s):.1f} MB/s cpu, "
      f"max RSS {rss / 2**20:.0f} MiB = {rss / size:.2f}x the input")
PY
done
ls -l "$work/s.db" | awk '{print "study size: " $5 " bytes"}'
rm -rf "$work"
