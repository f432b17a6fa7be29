#!/usr/bin/env bash
# Rewrites tests/golden/sample_logs.sha256 from PREYLAB (only for a change meant to alter outputs).
# Usage: tests/golden/update_golden.sh build/release/app/preylab
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
preylab="$(realpath "$1")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bash "$src/tests/golden/report_outputs.sh" "$preylab" "$work" --import "$src/sample_logs" \
  > "$src/tests/golden/sample_logs.sha256"
echo "wrote tests/golden/sample_logs.sha256 ($(wc -l < "$src/tests/golden/sample_logs.sha256") files)"
