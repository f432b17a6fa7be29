#!/usr/bin/env bash
# The README's main job: installs what the demo needs (scripts/install-deps.sh demo), builds only
# the `preylab` CLI (preset "demo": no tests, benchmarks or desktop app), imports the bundled
# sample_logs/ into a new study and writes the sim-vs-real validation report.
# Output: out/sample-study.db, out/validation/index.html (+ results.json, figures/, tables/).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/install-deps.sh demo
bash scripts/build.sh demo preylab
preylab=build/demo/app/preylab
mkdir -p out
rm -f out/sample-study.db out/sample-study.db-wal out/sample-study.db-shm
"$preylab" import --quiet --study out/sample-study.db sample_logs/
"$preylab" ls --study out/sample-study.db
"$preylab" validate --quiet --study out/sample-study.db --out out/validation --seed 1
echo "validation report: out/validation/index.html (demo took $(($(date +%s) - start)) s)"
