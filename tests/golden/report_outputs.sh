#!/usr/bin/env bash
# Every file `analyze` and `validate` write for one study, as "sha256  path" lines (paths relative
# to the output folder, sorted), so that two builds can be compared byte for byte.
# Usage: report_outputs.sh PREYLAB WORK_DIR (STUDY_DB | --import INPUT...)
#   STUDY_DB is copied first (validate records its look in the study it reads).
# The outputs land in WORK_DIR/analyze and WORK_DIR/validate; the manifest goes to stdout.
# The build's own git hash (provenance in results.json, set when CMake configures) is written as
# GIT_HASH before hashing, so the record holds for any commit that keeps the outputs.
set -euo pipefail
preylab=$1
work=$2
shift 2
mkdir -p "$work"
rm -rf "$work/analyze" "$work/validate" "$work/study.db" "$work/study.db-wal" "$work/study.db-shm"
export QT_QPA_PLATFORM=offscreen
if [[ $1 == --import ]]; then
  shift
  "$preylab" import --quiet --study "$work/study.db" "$@" > /dev/null
else
  cp "$1" "$work/study.db"
fi
"$preylab" analyze --quiet --study "$work/study.db" --out "$work/analyze" --seed 1 > /dev/null
"$preylab" validate --quiet --study "$work/study.db" --out "$work/validate" --seed 1 > /dev/null
git_hash=$("$preylab" --version | sed -n 's/.*(git \(.*\))$/\1/p')
[[ -n $git_hash ]] || { echo "report_outputs: no git hash in '$("$preylab" --version)'" >&2; exit 1; }
cd "$work"
find analyze validate -type f -print0 | LC_ALL=C sort -z | while IFS= read -r -d '' file; do
  printf '%s  %s\n' "$(sed "s/$git_hash/GIT_HASH/g" "$file" | sha256sum | cut -d' ' -f1)" "$file"
done
