#!/usr/bin/env bash
# Byte-for-byte comparison of two builds on the 2160-run benchmark study (docs/benchmarks.md,
# "Byte-identical outputs"): each build simulates the study (9 setups x 3 strategies x 40 sim + 40
# emulated lab runs, seed 1), imports it, and runs analyze and validate; the simulator's files and
# every output file must be the same. A change that restructures code runs it against the build
# of the commit before it.
# Usage: bench/golden/compare_builds.sh OLD_PREYLAB NEW_PREYLAB [WORK_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
old="$(realpath "$1")"
new="$(realpath "$2")"
work=${3:-/tmp/preylab-golden-2160}
rm -rf "$work" && mkdir -p "$work"
export QT_QPA_PLATFORM=offscreen
for side in old new; do
  preylab=${!side}
  start=$(date +%s)
  "$preylab" simulate --runs 40 --emit both --out "$work/$side/X" --quiet > /dev/null
  manifests=()
  for m in "$work/$side"/X/lab/*/session.toml; do manifests+=(--manifest "$m"); done
  # --lenient: the emulated downloads lose records on purpose (the lab profile).
  "$preylab" import --lenient --quiet --study "$work/$side/big.db" "$work/$side/X/sim" \
    "${manifests[@]}" > /dev/null 2>&1
  (cd "$work/$side/X" && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum) \
    > "$work/$side-simulate.sha256"
  bash "$here/../../tests/golden/report_outputs.sh" "$preylab" "$work/$side/reports" \
    "$work/$side/big.db" > "$work/$side-reports.sha256"
  echo "$side: $(wc -l < "$work/$side-simulate.sha256") simulator files," \
    "$(wc -l < "$work/$side-reports.sha256") report files in $(($(date +%s) - start)) s"
done
status=0
for what in simulate reports; do
  if cmp -s "$work/old-$what.sha256" "$work/new-$what.sha256"; then
    echo "$what: byte-identical"
  else
    echo "$what: DIFFER"
    diff "$work/old-$what.sha256" "$work/new-$what.sha256" | head -20
    status=1
  fi
done
exit $status
