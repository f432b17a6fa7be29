#!/usr/bin/env bash
# Lint lane: clang-format 14 on every C++ file (no reformatting: a difference fails), then
# clang-tidy 14 (.clang-tidy) on the sources of the Qt-free modules, with the compile commands of
# the clang ASan build (scripts/test-asan.sh configures it). app/ is left to the compiler's
# -Werror: clang-tidy through the Qt headers would cost CI minutes we do not have.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
clang-format --dry-run --Werror "${files[@]}"
echo "lint: clang-format clean (${#files[@]} files)"
[[ -f build/asan/compile_commands.json ]] || cmake --preset asan > /dev/null
mapfile -t sources < <(git ls-files 'core/*.cpp' 'stats/*.cpp' 'parsers/*.cpp' 'sim/*.cpp' \
  'analysis/*.cpp' 'calibration/*.cpp' 'usecases/*.cpp')
run-clang-tidy -quiet -p build/asan -j "$(nproc)" "${sources[@]}" > build/asan/clang-tidy.log 2>&1 \
  || { grep -E "(warning|error):" build/asan/clang-tidy.log | sort -u; exit 1; }
echo "lint: clang-tidy clean (${#sources[@]} sources)"
