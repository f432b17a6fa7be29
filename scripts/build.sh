#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release), all targets or only the ones named.
# CMake's and the compiler's output go to build/<preset>.log; on failure its errors and last
# lines are printed with the log's path.
# Usage: scripts/build.sh [PRESET] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
shift || true
targets=()
for t in "$@"; do targets+=(--target "$t"); done
mkdir -p build
log="build/$preset.log"
start=$(date +%s)
if ! { cmake --preset "$preset" && cmake --build --preset "$preset" -j "$(nproc)" "${targets[@]}"; } \
  > "$log" 2>&1; then
  grep -E "error:|Error|FAILED:" "$log" | head -n 30 >&2 || true
  tail -n 15 "$log" >&2
  echo "build ($preset): failed; the whole log is $log" >&2
  exit 1
fi
echo "build ($preset${*:+: $*}): done in $(($(date +%s) - start)) s (log: $log)"
