#!/usr/bin/env bash
# End-to-end test of the simulator commands through the `preylab` CLI (ctest label "cli").
# Usage: cli_sim_test.sh path/to/preylab
set -euo pipefail
preylab=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$preylab" strategies | grep -q '^labella' || fail "strategies lists labella"
"$preylab" strategies --json | grep -q '"schema_version": 1' || fail "strategies --json"

common=(--sizes 2,4 --prey-probabilities 0.01 --runs 2 --duration 600 --seed 9 --quiet)
"$preylab" simulate "${common[@]}" --out "$work/a" --threads 1 --emit both --summary "$work/a.csv"
"$preylab" simulate "${common[@]}" --out "$work/b" --threads 2 --emit both --summary "$work/b.csv"
cmp "$work/a.csv" "$work/b.csv" || fail "summary differs between 1 and 2 threads"
diff -r "$work/a" "$work/b" || fail "outputs differ between 1 and 2 threads"
grep -q '^sim,FALSE,4x0.01,4,0.01,alliance,2,' "$work/a.csv" || fail "summary row for sim 4x0.01 alliance"
grep -q '^real,TRUE,2x0.01,2,0.01,li,' "$work/a.csv" || fail "summary row for emulated 2x0.01 li"
grep -q '^emulated = true' "$work/a/lab/4x0.01/session.toml" || fail "manifest labelled emulated"
ls "$work/a/lab/4x0.01/labella/run-0001/robot-4.rcx" > /dev/null || fail "rcx download per robot"

# Resume: nothing is simulated again; a design file gives the same campaign. (Without --quiet:
# the "simulate: N runs (M reused)" note on stderr is one --quiet removes.)
"$preylab" simulate "${common[@]:0:10}" --out "$work/a" --emit both --summary "$work/c.csv" \
  2> "$work/log"
grep -q '(24 reused)' "$work/log" || fail "rerun reuses all outputs: $(cat "$work/log")"
cat > "$work/design.toml" <<'TOML'
sizes = [2, 4]
prey_probabilities = [0.01]
strategies = ["labella", "alliance", "li"]
runs = 2
seed = 9
duration_s = 600
TOML
"$preylab" simulate --design "$work/design.toml" --out "$work/d" --quiet --summary "$work/d.csv"
diff -r "$work/a/sim" "$work/d/sim" || fail "design file and options give different campaigns"

# Shards merge to the whole campaign.
"$preylab" simulate "${common[@]}" --out "$work/e" --shard 1/2 --summary /dev/null
"$preylab" simulate "${common[@]}" --out "$work/e" --shard 2/2 --summary /dev/null
diff -r "$work/a/sim" "$work/e/sim" || fail "shards 1/2 + 2/2 differ from the whole"

# instances generate writes the instances the campaign uses.
"$preylab" instances generate --prey-probability 0.01 --count 2 --duration 600 --seed 9 \
  --out "$work/inst" > /dev/null
cmp "$work/inst/p0.01-s0001.instance" "$work/a/sim/instances/p0.01-s0001.instance" \
  || fail "instances generate differs from simulate's instance"

# Usage errors exit with 1, rejected input with 2.
set +e
"$preylab" simulate --out "$work/x" --strategies nope --quiet 2> /dev/null; rc=$?
[[ $rc -eq 2 ]] || fail "unknown strategy: exit $rc, expected 2"
"$preylab" simulate --out "$work/x" --shard 3/2 --quiet 2> /dev/null; rc=$?
[[ $rc -eq 1 ]] || fail "bad shard: exit $rc, expected 1"
set -e
echo "cli_sim_test: ok"
