#!/usr/bin/env bash
# The README's example session (the lines between the readme-examples markers) run exactly as
# written, from a folder laid out as the repository root (sample_logs/ linked in), with the
# built preylab first on PATH; then the files they promise are checked (ctest label "cli").
# Usage: readme_examples_test.sh SOURCE_DIR path/to/preylab
set -euo pipefail
src=$1
preylab=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ln -s "$src/sample_logs" "$work/sample_logs"
PATH="$(cd "$(dirname "$preylab")" && pwd):$PATH"
export PATH
[[ "$(command -v preylab)" -ef "$preylab" ]] || fail "preylab on PATH is not the built one"
examples=$(sed -n '/<!-- readme-examples:begin -->/,/<!-- readme-examples:end -->/p' \
  "$src/README.md" | grep '^    preylab ' | sed 's/^    //; s/[[:space:]][[:space:]]*#.*$//')
[[ $(wc -l <<< "$examples") -ge 5 ]] || fail "no README examples found between the markers"
cd "$work"
while IFS= read -r example; do
  echo "+ $example"
  bash -c "$example" > out.txt 2> err.txt || fail "README example failed: $example
$(cat out.txt err.txt)"
done <<< "$examples"
[[ -s report/index.html && -s report/results.json ]] || fail "analyze wrote no report/"
[[ -s validation/index.html ]] || fail "validate wrote no validation/"
grep -q '<svg' hist.svg || fail "histogram wrote no SVG"
head -1 runs.csv | grep -q '^run_id,source,emulated,' || fail "runs.csv header"
[[ ! -e ./- ]] || fail "a file named - was written"
# The last example re-imports the lab session from stdin: identical content is a no-op.
grep -q ': 0 runs added, 15 unchanged' out.txt || fail "import from stdin: $(cat out.txt err.txt)"
echo "readme_examples_test: ok"
