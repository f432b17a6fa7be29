#!/usr/bin/env bash
# The README's main job: installs dependencies, builds, imports the bundled sample_logs/ into a
# new study and writes the sim-vs-real validation report.
# Output: out/sample-study.db, out/validation/index.html (+ results.json, figures/, tables/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
preylab=build/release/app/preylab
mkdir -p out
rm -f out/sample-study.db out/sample-study.db-wal out/sample-study.db-shm
"$preylab" import --study out/sample-study.db sample_logs/
"$preylab" ls --study out/sample-study.db
"$preylab" validate --study out/sample-study.db --out out/validation --seed 1
echo "validation report: out/validation/index.html"
