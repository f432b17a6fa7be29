#!/usr/bin/env bash
# `preylab simulate --lab-seed` end to end (ctest label "cli"): the same lab seed gives
# byte-identical emulated sessions, another lab seed other downloads on the same instances, and
# the seed is recorded in the manifest and the one-line report.
# Usage: cli_lab_seed_test.sh path/to/preylab
set -uo pipefail
preylab=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# No --quiet: the stderr note that names the lab seed is one --quiet removes.
common=(--sizes 4 --prey-probabilities 0.01 --runs 2 --duration 600 --seed 3
        --emit rcx --summary /dev/null)
"$preylab" simulate "${common[@]}" --out "$work/a" --lab-seed 7 --threads 1 2> "$work/a.log" \
  || fail "simulate --lab-seed 7"
"$preylab" simulate "${common[@]}" --out "$work/b" --lab-seed 7 --threads 2 2> /dev/null \
  || fail "simulate --lab-seed 7 again"
"$preylab" simulate "${common[@]}" --out "$work/c" --lab-seed 8 2> /dev/null \
  || fail "simulate --lab-seed 8"
diff -r "$work/a" "$work/b" > /dev/null || fail "same --lab-seed is not byte-identical"
diff -r "$work/a/lab/4x0.01/instances" "$work/c/lab/4x0.01/instances" > /dev/null \
  || fail "instances changed with the lab seed"
cmp -s "$work/a/lab/4x0.01/labella/run-0000/robot-1.rcx" \
  "$work/c/lab/4x0.01/labella/run-0000/robot-1.rcx" && fail "another --lab-seed, same download"
grep -q 'lab seed 7' "$work/a/lab/4x0.01/session.toml" || fail "manifest names the lab seed"
grep -q 'lab seed 7' "$work/a.log" || fail "report names the lab seed"
echo "cli_lab_seed_test: ok"
