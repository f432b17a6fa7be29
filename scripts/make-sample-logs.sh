#!/usr/bin/env bash
# Regenerates sample_logs/ from scratch with the simulator (deterministic: same bytes every time).
#   sample_logs/sim/  simulated campaign of the two setups run on real robots, 4x0.005 and
#                     4x0.01: 40 runs per strategy (labella, alliance, li), seed 2005.
#   sample_logs/lab/  EMULATED lab sessions (lab profile, not real robots) for the same two
#                     setups: 5 instances (replicates 0-4 of the simulated ones) x 3 strategies
#                     x 4 robots: RCX downloads, a manifest per setup, the instance files.
#                     No lost IR records and no halted runs (sim/params/lab-sample.toml): 5
#                     complete blocks per setup, the thesis' real-robot design. Robot, sensor
#                     and lab noise from lab seed 2006, independent of the sim runs' streams.
# Usage: scripts/make-sample-logs.sh [path/to/preylab]   (default: build/release/app/preylab)
set -euo pipefail
cd "$(dirname "$0")/.."
preylab=${1:-build/release/app/preylab}
if [[ ! -x "$preylab" ]]; then
  echo "make-sample-logs: $preylab not found; build first (scripts/build.sh release)" >&2
  exit 1
fi
rm -rf sample_logs/sim sample_logs/lab
common=(--sizes 4 --prey-probabilities 0.005,0.01 --strategies labella,alliance,li --seed 2005
        --out sample_logs --quiet)
"$preylab" simulate "${common[@]}" --runs 40 --emit sim --summary /dev/null
"$preylab" simulate "${common[@]}" --runs 5 --emit rcx --lab-params sim/params/lab-sample.toml \
  --lab-seed 2006 --summary /dev/null
du -sh sample_logs
