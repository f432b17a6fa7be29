#!/usr/bin/env bash
# Every results.json, CSV and figure that `analyze` and `validate` write for sample_logs/ is byte
# for byte the one recorded in tests/golden/sample_logs.sha256: a change that restructures the
# code must not change a result. A change that means to change outputs regenerates the record
# with `tests/golden/update_golden.sh build/release/app/preylab` and says why in its commit.
# Usage: golden_outputs_test.sh SOURCE_DIR PREYLAB
set -uo pipefail
src=$1
preylab=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if ! bash "$src/tests/golden/report_outputs.sh" "$preylab" "$work" --import "$src/sample_logs" \
  > "$work/now.sha256"; then
  echo "FAIL: analyze/validate on sample_logs did not run"
  exit 1
fi
if ! diff -u "$src/tests/golden/sample_logs.sha256" "$work/now.sha256"; then
  echo "FAIL: outputs differ from tests/golden/sample_logs.sha256 (lines above: - recorded, + now)"
  exit 1
fi
echo "all $(wc -l < "$work/now.sha256") output files byte-identical"
