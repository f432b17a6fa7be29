#!/usr/bin/env bash
# `preylab check`: every import rule, nothing written. Exit 0 on sample_logs/, 2 with the
# rule's id at file:line on a broken copy, --json lists the diagnostics, --study reports
# conflicts, and the study is left as it was. Usage: cli_check_test.sh SOURCE_DIR preylab
set -euo pipefail
src=$1
preylab=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$preylab" check "$src/sample_logs/sim" > "$work/out.txt" 2> "$work/err.txt" ||
  fail "check of sample_logs/sim: $(cat "$work/out.txt" "$work/err.txt")"
grep -q "0 errors, 0 warnings" "$work/out.txt" || fail "summary: $(cat "$work/out.txt")"

# A lab session whose robot 1 comes back once more without leaving (a return line doubled
# with a later time): refused by back-without-leave at the RCX line.
cp -r "$src/tests/parsers/fixtures/session" "$work/session"
sed -i 's/^6 91000 5 0$/6 91000 5 0\n7 95000 5 0/; s/^END 6 OK$/END 7 OK/' "$work/session/robot1.rcx"
set +e
"$preylab" check --manifest "$work/session/session.toml" > "$work/out.txt" 2> "$work/err.txt"
code=$?
set -e
[[ $code -eq 2 ]] || fail "broken session: exit $code, expected 2"
grep -q "robot1.rcx:11: error: .*\[back-without-leave\]" "$work/err.txt" ||
  fail "no back-without-leave at robot1.rcx:11: $(cat "$work/err.txt")"
set +e
"$preylab" check --json --manifest "$work/session/session.toml" > "$work/out.json" 2> /dev/null
code=$?
set -e
[[ $code -eq 2 ]] || fail "--json: exit $code, expected 2"
python3 - "$work/out.json" <<'PY' || fail "--json: $(cat "$work/out.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["accepted"] is False and d["errors"] == 1, d
(diag,) = [x for x in d["diagnostics"] if x["severity"] == "error"]
assert diag["code"] == "back-without-leave" and diag["line"] == 11, diag
PY

# Against a study: the same session imported, then a changed copy is a conflict.
"$preylab" import --study "$work/s.db" --manifest "$src/tests/parsers/fixtures/session/session.toml" -q
before=$(sha256sum "$work/s.db")
"$preylab" check --study "$work/s.db" --manifest "$src/tests/parsers/fixtures/session/session.toml" \
  > "$work/out.txt" 2>&1 || fail "check against the study: $(cat "$work/out.txt")"
grep -q "1 unchanged" "$work/out.txt" || fail "unchanged run: $(cat "$work/out.txt")"
cp -r "$src/tests/parsers/fixtures/session" "$work/changed"
sed -i 's/^END 5 OK$/6 261000 6 400\nEND 6 OK/' "$work/changed/robot2.rcx"
set +e
"$preylab" check --study "$work/s.db" --manifest "$work/changed/session.toml" > /dev/null 2> "$work/err.txt"
code=$?
set -e
[[ $code -eq 2 ]] || fail "conflict: exit $code, expected 2"
grep -q "\[run-conflict\]" "$work/err.txt" || fail "no run-conflict: $(cat "$work/err.txt")"
"$preylab" check --study "$work/s.db" --replace --manifest "$work/changed/session.toml" -q > /dev/null ||
  fail "--replace: the conflict should be accepted"
[[ "$(sha256sum "$work/s.db")" == "$before" ]] || fail "check changed the study"
echo "cli_check_test: ok"
