#!/usr/bin/env bash
# The input/output conventions of every command, as a new user meets them: `-` reads stdin for
# every file input (import, TOML inputs) and `--out -` writes stdout for every file output (a
# folder output refuses it); errors on stdin name <stdin>:LINE and write nothing; --quiet on
# every command leaves stdout as it is and nothing but warnings and errors on stderr; --json
# with schema_version on every command that prints results (ctest label "cli").
# Usage: cli_io_test.sh SOURCE_DIR path/to/preylab
set -uo pipefail
src=$1
preylab=$2
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
samples="$src/sample_logs"
log="$samples/sim/4x0.01/li/run-0000.simlog"
p() { "$preylab" "$@"; }

# 1. import -: one log from stdin, format detected by content, kept under --stdin-name.
p import --study S.db "$samples/sim/instances" > /dev/null || fail "import instances"
p import --study S.db --stdin-name runs/li-0.simlog - < "$log" > out.txt 2> err.txt ||
  fail "import - exit $?: $(cat err.txt)"
grep -q '1 run added.*1 raw file stored' out.txt || fail "import - summary: $(cat out.txt)"
p export --study S.db --table runs --out runs.csv -q || fail "export after import -"
grep -q ',runs/li-0.simlog' runs.csv || fail "the run's source file is not the --stdin-name"
p export-raw --study S.db --out raw -q > /dev/null || fail "export-raw"
raw=$(grep -l . raw/*/li-0.simlog 2> /dev/null | head -1)
cmp -s "$raw" "$log" || fail "the raw input kept from stdin is not byte-identical"
# The same bytes again: a no-op, as for a file.
p import --study S.db - < "$log" > out.txt 2>&1 || fail "re-import - exit $?"
grep -q '0 runs added, 1 unchanged' out.txt || fail "re-import - is no no-op: $(cat out.txt)"

# An unnamed input is exported as "stdin".
p import --study U.db "$samples/sim/instances/p0.01-s0000.instance" -q > /dev/null
p import --study U.db - < "$log" > /dev/null || fail "import - without a name"
p export-raw --study U.db --out raw-u --json -q > raw-u.json || fail "export-raw of <stdin>"
grep -q '"original_path": "<stdin>"' raw-u.json || fail "the unnamed input is not <stdin>"
cmp -s raw-u/*/stdin "$log" || fail "the unnamed input is not exported as DIR/<sha256>/stdin"

# On a terminal, import - says it is reading it (python3's pty gives it one; Ctrl-D ends it).
if python3 -c 'import pty' 2> /dev/null; then
  python3 - "$preylab" > tty.txt 2>&1 <<'PY'
import os, pty, sys, time
pid, fd = pty.fork()
if pid == 0:
    os.execv(sys.argv[1], ["preylab", "import", "--study", "T.db", "-"])
time.sleep(0.3)
os.write(fd, b"\x04")
out = b""
try:
    while chunk := os.read(fd, 4096):
        out += chunk
except OSError:
    pass
sys.stdout.write(out.decode(errors="replace"))
PY
  grep -q 'reading the input - from the terminal; end it with Ctrl-D' tty.txt ||
    fail "no hint when - is the terminal: $(cat tty.txt)"
fi

# 2. Errors on stdin name <stdin>:LINE (or the --stdin-name) and write nothing.
hash_before=$(p ls --study S.db --json | grep study_content_hash)
sed '5s/.*/colony_size four/' "$log" > bad.simlog            # an error on line 5
sed '12s/.*/garbage line here/' "$log" > warned.simlog       # a warning on line 12
p import --study S.db - < bad.simlog > /dev/null 2> err.txt
[[ $? -eq 2 ]] || fail "a bad log on stdin should exit 2"
grep -q '^<stdin>:5:[0-9]*: error: ' err.txt || fail "errors do not name <stdin>:LINE: $(cat err.txt)"
grep -q 'nothing was written' err.txt || fail "no all-or-nothing message: $(cat err.txt)"
p import --study S.db --stdin-name lab.simlog - < bad.simlog > /dev/null 2> err.txt
grep -q '^lab.simlog:5:' err.txt || fail "errors do not name the --stdin-name: $(cat err.txt)"
[[ "$(p ls --study S.db --json | grep study_content_hash)" == "$hash_before" ]] ||
  fail "a rejected stdin import changed the study"
p import --study New.db - < bad.simlog > /dev/null 2>&1
[[ ! -e New.db ]] || fail "a rejected stdin import created a study"
p import --study S.db --stdin-name x "$samples/sim/instances" > /dev/null 2> err.txt
[[ $? -eq 1 ]] || fail "--stdin-name without - should be a usage error"
printf '' | p import --study S.db - > /dev/null 2> err.txt
grep -q '^<stdin>: error: the file is empty' err.txt || fail "empty stdin: $(cat err.txt)"

# 3. A manifest from stdin: its relative paths are resolved against --stdin-name's folder.
manifest="$samples/lab/4x0.01/session.toml"
p import --study L.db --manifest - < "$manifest" > /dev/null 2> err.txt
[[ $? -eq 2 ]] || fail "a manifest on stdin without a name resolves against the current folder"
grep -q '^<stdin>:[0-9]*: error: .*cannot be read \[missing-file\]' err.txt ||
  fail "missing RCX of a stdin manifest: $(head -3 err.txt)"
# shellcheck disable=SC2094 # the manifest is read, only its name is passed
p import --study L.db --stdin-name "$manifest" --manifest - < "$manifest" > out.txt 2> err.txt ||
  fail "manifest from stdin with --stdin-name: $(head -3 err.txt)"
grep -q '15 runs added' out.txt || fail "manifest from stdin: $(cat out.txt)"
p import --study L.db --manifest - < "$samples/sim/instances/p0.01-s0000.instance" \
  > /dev/null 2> err.txt
grep -q "^<stdin>: error: given as a manifest but its content is of another format (instance)" \
  err.txt || fail "wrong format on stdin: $(cat err.txt)"

# An emulated lab run is shown as emulated, never as real (as `ls` does).
p show --study L.db real:4x0.01:li:p0.01-s0001 > show.txt || fail "show exit $?"
grep -q '^  source  *emulated (lab format, generated by the simulator' show.txt ||
  fail "show: the source of an emulated run: $(grep '^  source' show.txt)"
grep '^  source' show.txt | grep -q real && fail "show calls an emulated run real"

# 4. TOML inputs from stdin: --params, --lab-params, --design (simulate, instances generate).
sim_loud=(--sizes 2 --prey-probabilities 0.01 --strategy fixed --runs 1 --duration 60)
sim_args=("${sim_loud[@]}" -q)
p simulate "${sim_args[@]}" --out sim-file --params "$src/sim/params/default.toml" > file.csv ||
  fail "simulate --params FILE"
p simulate "${sim_args[@]}" --out sim-stdin --params - < "$src/sim/params/default.toml" \
  > stdin.csv || fail "simulate --params -"
cmp -s file.csv stdin.csv || fail "--params - and --params FILE differ"
printf 'sizes = [2]\nprey_probabilities = [0.01]\nstrategies = ["fixed"]\nruns = 1\nduration_s = 60\n' \
  > design.toml
p simulate --out sim-design --design - -q < design.toml > design.csv || fail "simulate --design -"
[[ $(wc -l < design.csv) -eq 2 ]] || fail "--design - ran another design: $(cat design.csv)"
printf 'sizes = [2\n' | p simulate --out never --design - > /dev/null 2> err.txt
[[ $? -eq 2 ]] || fail "a bad design on stdin should exit 2"
grep -q '^<stdin>:[0-9]' err.txt || fail "design error does not name <stdin>:LINE: $(cat err.txt)"
p instances generate --prey-probability 0.01 --count 1 --seed 2 --duration 60 --out inst \
  --params - < "$src/sim/params/default.toml" > /dev/null || fail "instances generate --params -"
p simulate "${sim_args[@]}" --out never --params - --lab-params - < /dev/null > /dev/null 2> err.txt
[[ $? -eq 1 ]] || fail "stdin named twice should be a usage error"
grep -q 'stdin (-) can be read only once' err.txt || fail "stdin twice: $(cat err.txt)"
p simulate "${sim_args[@]}" --out never --executor slurm --params - < /dev/null > /dev/null 2> err.txt
[[ $? -eq 1 ]] || fail "--executor slurm with --params - should be a usage error"
[[ ! -e never ]] || fail "a refused simulate wrote its folder"

# 5. --out -: stdout for every file output; a folder output refuses it.
# (into files, not `| head`: under pipefail a closed pipe would fail the writer)
p export --study S.db --table runs --out - -q > export.out || fail "export --out - exit $?"
head -1 export.out | grep -q '^run_id,source,emulated,' || fail "export --out -"
p histogram --study L.db --setup 4x0.01 --format csv --out - -q > hist.out || fail "histogram exit"
head -1 hist.out | grep -q '^source,emulated,setup,' || fail "histogram --out -"
p simulate "${sim_args[@]}" --out sim-file --summary - > summary.out || fail "simulate exit"
[[ $(wc -l < summary.out) -eq 2 ]] || fail "simulate --summary -: $(cat summary.out)"
for folder_command in "simulate ${sim_args[*]}" \
  "instances generate --prey-probability 0.01 --count 1 --seed 2" "export-raw --study S.db" \
  "analyze --study L.db" "validate --study L.db"; do
  # shellcheck disable=SC2086
  p $folder_command --out - > /dev/null 2> err.txt
  [[ $? -eq 1 ]] || fail "$folder_command --out - should be a usage error"
  grep -q 'stdout cannot take one' err.txt || fail "$folder_command --out -: $(cat err.txt)"
done
# A study is an SQLite file opened in place: --study - is a usage error on every command.
for study_command in "import $log" ls "show x" "export --table runs" "export-raw --out r" \
  "analyze --out r" "validate --out r" "histogram --setup 4x0.01 --out h.csv"; do
  # shellcheck disable=SC2086
  p $study_command --study - < /dev/null > /dev/null 2> err.txt
  [[ $? -eq 1 ]] || fail "$study_command --study - should be a usage error"
  grep -q 'never stdin or stdout' err.txt || fail "$study_command --study -: $(cat err.txt)"
done
[[ ! -e ./- ]] || fail "a file or folder named - was written"

# 6. --quiet on every command: stdout unchanged, stderr empty (these inputs have no warnings).
quiet_commands=(
  "import --study Q.db --manifest $manifest"
  "ls --study L.db"
  "show --study L.db real:4x0.01:li:p0.01-s0001"
  "export --study L.db --table robots --out robots.csv"
  "export-raw --study L.db --force --out raw-l"
  "strategies"
  "instances generate --prey-probability 0.01 --count 1 --seed 2 --duration 60 --out inst"
  "simulate ${sim_loud[*]} --out sim-file"
  "histogram --study L.db --setup 4x0.01 --out hist.csv"
  "stats friedman runs.csv --block instance_id --treatment strategy --value retrieved_prey"
  "stats adjust 0.01 0.04"
  "stats floor --pairs 10"
  "analyze --study L.db --resamples 200 --out report"
  "validate --study L.db --resamples 200 --power-replicates 10 --out validation"
)
p import --study Q.db "$samples/sim/instances" > /dev/null
p export --study L.db --table runs --out runs.csv -q
for command in "${quiet_commands[@]}"; do
  # shellcheck disable=SC2086
  p $command > loud.txt 2> loud-err.txt || fail "$command exit $?: $(cat loud-err.txt)"
  # shellcheck disable=SC2086
  p $command --quiet > quiet.txt 2> quiet-err.txt || fail "$command --quiet exit $?"
  [[ -s quiet-err.txt ]] && fail "$command --quiet wrote to stderr: $(head -3 quiet-err.txt)"
  # The same result on stdout (a re-import reports "unchanged"; simulate reuses its runs).
  case "$command" in
    import* | simulate*) ;;
    *) cmp -s loud.txt quiet.txt || fail "$command --quiet changed stdout" ;;
  esac
done
# What --quiet removes: the notes on stderr.
p export --study L.db --table runs --out r.csv 2>&1 | grep -q '^wrote ' || fail "export note"
p simulate "${sim_loud[@]}" --out sim-file 2>&1 > /dev/null | grep -q '^simulate: ' ||
  fail "simulate note"
# Warnings stay under --quiet.
p import --study S.db --lenient --quiet - < warned.simlog > /dev/null 2> err.txt
grep -q '^<stdin>:12:1: warning: ' err.txt || fail "--quiet hid a warning: $(cat err.txt)"
p import --study S.db --quiet --verbose - < "$log" > /dev/null 2>&1
[[ $? -eq 1 ]] || fail "import --quiet --verbose should be a usage error"
# Every command but help takes --quiet and --json (where it prints results).
for command in import ls show export export-raw strategies "instances generate" simulate \
  analyze validate histogram calibrate "stats friedman" "stats permutation" "stats posthoc" \
  "stats adjust" "stats floor"; do
  # shellcheck disable=SC2086
  p $command --help > help.txt 2>&1
  grep -q -- '--quiet' help.txt || fail "$command has no --quiet"
  grep -q -- '--json' help.txt || fail "$command has no --json"
done

# 7. --json with schema_version on every command that prints results.
json_commands=(
  "import --study Q.db --manifest $manifest"
  "ls --study L.db"
  "show --study L.db real:4x0.01:li:p0.01-s0001"
  "export --study L.db --table runs"
  "export-raw --study L.db --force --out raw-l"
  "strategies"
  "instances generate --prey-probability 0.01 --count 1 --seed 2 --duration 60 --out inst"
  "simulate ${sim_args[*]} --out sim-file"
  "histogram --study L.db --setup 4x0.01 --out hist.csv"
  "stats friedman runs.csv --block instance_id --treatment strategy --value retrieved_prey"
  "stats posthoc runs.csv --block instance_id --treatment strategy --value retrieved_prey"
  "stats permutation runs.csv --block instance_id --treatment strategy --value retrieved_prey --a labella --b li"
  "stats adjust 0.01 0.04"
  "stats floor --pairs 10"
  "analyze --study L.db --resamples 200 --out report"
  "validate --study L.db --resamples 200 --power-replicates 10 --out validation"
)
for command in "${json_commands[@]}"; do
  # shellcheck disable=SC2086
  p $command --json -q > out.json 2> err.txt || fail "$command --json exit $?: $(cat err.txt)"
  grep -q '^  "schema_version": 1,' out.json || fail "$command --json: no schema_version 1"
done
p export --study L.db --table runs --json --format csv > /dev/null 2>&1
[[ $? -eq 1 ]] || fail "export --json --format csv should be a usage error"

if ((failures > 0)); then
  echo "cli_io_test: $failures failure(s)"
  exit 1
fi
echo "cli_io_test: ok"
