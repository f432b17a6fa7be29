#!/usr/bin/env bash
# Lists every function longer than LIMIT lines (default 120) in the project's C++ sources, longest
# first, as "lines path:line name"; exits 1 when there is one (the "small pieces" rule of
# docs/architecture.md). Function extents come from Universal Ctags (its `end` field).
# Usage: scripts/long-functions.sh [LIMIT]
set -euo pipefail
cd "$(dirname "$0")/.."
limit=${1:-120}
ctags --fields=+ne --c++-kinds=f --languages=C++ --output-format=json -R \
  stats core parsers analysis sim calibration app usecases 2> /dev/null |
  python3 -c '
import json, sys
limit = int(sys.argv[1])
rows = []
for line in sys.stdin:
    tag = json.loads(line)
    if tag.get("kind") == "function" and "end" in tag:
        n = tag["end"] - tag["line"] + 1
        if n > limit:
            rows.append((n, tag["path"], tag["line"], tag["name"]))
for n, path, line, name in sorted(rows, reverse=True):
    print(f"{n} {path}:{line} {name}")
sys.exit(1 if rows else 0)
' "$limit"
