#!/usr/bin/env bash
# ASan+UBSan lane: builds the Qt-free modules with clang sanitizers, runs their tests, then a
# short libFuzzer smoke run per parser and of the semantic layer (fuzz_semantic) (FUZZ_SECONDS,
# default 30 each) over its seed corpus (tests/fuzz/corpus/<name>).
# The smoke uses a fixed libFuzzer seed (FUZZ_SEED, default 1) so a CI run is reproducible; the
# long fuzzing campaigns (docs/benchmarks.md) use random seeds, and what they find is pinned in
# tests/parsers/fuzz_regression_test.cpp and the corpora.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh ci
bash scripts/build.sh asan
ctest --preset asan
seconds="${FUZZ_SECONDS:-30}"
shopt -s nullglob
for fuzzer in build/asan/tests/fuzz/fuzz_*; do
  [[ -x "$fuzzer" ]] || continue
  name=$(basename "$fuzzer")
  corpus="tests/fuzz/corpus/${name#fuzz_}"
  work=$(mktemp -d)
  cp -r "$corpus"/. "$work"/ 2>/dev/null || true
  echo "fuzz smoke: $name for ${seconds}s"
  "$fuzzer" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=0 "$work" 2>"$work.log" \
    || { tail -40 "$work.log"; exit 1; }
  rm -rf "$work" "$work.log"
done
echo "asan lane: ok"
