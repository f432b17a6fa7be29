#!/usr/bin/env bash
# The README's test command: installs dependencies, builds the release preset (warnings are
# errors) and runs every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh test
bash scripts/build.sh release
export QT_QPA_PLATFORM=offscreen
ctest --preset release
