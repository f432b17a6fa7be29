#!/usr/bin/env bash
# `preylab calibrate` end to end on a tiny problem: same seed -> same outputs for 1 and 2
# threads, resume from the evaluation cache, rejected inputs, and the chosen set as --params.
# Usage: cli_calibrate_test.sh PREYLAB SOURCE_DIR
set -euo pipefail
preylab=$1
source "$2/tests/support/test_lib.sh"
enter_scratch_dir

{
  tiny_targets 3 2
  printf '[[conclusion]]\nkind = "lowest_capture"\nstrategy = "alliance"\n'
} >targets.toml
cat >space.toml <<'T'
[carry_speed_cm_s]
low = 0.7
high = 1.3
[prey_sensor_range_cm]
low = 15.0
high = 30.0
T
common=(calibrate --targets targets.toml --space space.toml --population 6 --generations 3)
args=("${common[@]}" --seed 5 --quiet)

"$preylab" "${args[@]}" --threads 1 --out one >one.csv
"$preylab" "${args[@]}" --threads 2 --out two >two.csv
for f in posterior.csv chosen.toml heldout.csv heldout-conclusions.csv; do
  cmp "one/$f" "two/$f" || fail "$f differs between 1 and 2 threads"
done
cmp one.csv two.csv || fail "stdout differs between 1 and 2 threads"
[[ $(wc -l <one/generations.csv) -eq 4 ]] || fail "expected 3 generations in generations.csv"
grep -q '<svg' one/report.html || fail "report.html has no plot"
grep -q 'Held-out check' one/report.html || fail "report.html has no held-out section"
grep -q '^carry_speed_cm_s = ' one/chosen.toml || fail "chosen.toml lacks the fitted parameter"

# Another seed, another posterior.
"$preylab" "${common[@]}" --seed 6 --quiet --threads 2 --out other >/dev/null
cmp -s one/posterior.csv other/posterior.csv && fail "seeds 5 and 6 gave the same posterior"

# Resume: drop the last generation's evaluations and every output; the rerun evaluates only
# what is missing and ends with the same files.
cp -r one resumed
rm resumed/posterior.csv resumed/chosen.toml resumed/heldout.csv resumed/evaluations/g02-*.tsv
"$preylab" "${common[@]}" --seed 5 --threads 2 --out resumed >/dev/null 2>resume.log
grep -q 'reused [0-9]* cached evaluation batches' resume.log || fail "resume did not reuse the cache"
for f in posterior.csv chosen.toml heldout.csv; do
  cmp "one/$f" "resumed/$f" || fail "$f differs after resuming"
done

# The chosen set is a valid --params file.
"$preylab" simulate --params one/chosen.toml --sizes 2 --prey-probabilities 0.01 --runs 1 \
  --duration 60 --out sim --quiet >/dev/null || fail "chosen.toml is not a valid --params file"

# A [min_delay] constraint (thesis §5.2: 45 s) truncates the prior: every particle's world keeps
# it (in the default world version 2 carry speeds below about 0.73 cm/s take longer than 50 s;
# a third of the prior lies below 0.7), and the chosen set's value is
# written into chosen.toml and the report.
{ cat targets.toml; printf '[min_delay]\ntarget_s = 45.0\ntolerance_s = 5.0\n'; } >constrained.toml
printf '[carry_speed_cm_s]\nlow = 0.3\nhigh = 1.3\n' >wide.toml
"$preylab" calibrate --targets constrained.toml --space wide.toml --population 6 --generations 2 \
  --seed 5 --quiet --threads 2 --out constrained >/dev/null
grep -q '^# min_delay scenario: ' constrained/chosen.toml || fail "chosen.toml lacks min_delay"
grep -q 'min_delay scenario within 45.0' constrained/report.html || fail "report lacks min_delay"
slowest=$(awk -F, 'NR > 1 { if (min == "" || $7 < min) min = $7 } END { print min }' \
  constrained/posterior.csv)
awk -v v="$slowest" 'BEGIN { exit !(v > 0.7) }' ||
  fail "a particle with carry speed $slowest cm/s passed the min_delay constraint"

# --check-only judges a params file on the fresh seeds and keeps the targets' min_delay
# constraint in view: one line for it, then one per seed; --json carries both. The built-in
# world (46.1 s) is inside 45 ± 5 s; a carry speed of 0.4 cm/s is far outside it.
"$preylab" calibrate --check-only --targets constrained.toml --seed 5 --out check >check.txt
grep -q '^min_delay: 4[0-9]\.[0-9] s (target 45 ± 5 s)$' check.txt ||
  fail "check-only: no min_delay line: $(cat check.txt)"
[[ $(grep -c '^held-out seed [01]: [01]/2 cells within 10 points.*; conclusions held: [01] of 1$' \
  check.txt) -eq 2 ]] ||
  fail "check-only: expected a line per held-out seed: $(cat check.txt)"
[[ -s check/heldout.csv ]] || fail "check-only wrote no heldout.csv"
printf 'profile = "default"\n[robot]\ncarry_speed_cm_s = 0.4\n' >slow.toml
"$preylab" calibrate --check-only --targets constrained.toml --seed 5 --params slow.toml \
  --out check-slow >slow.txt
grep -q '^min_delay: .* -- OUTSIDE$' slow.txt || fail "check-only: a slow world not flagged: $(cat slow.txt)"
"$preylab" calibrate --check-only --targets constrained.toml --seed 5 --out check-json --json \
  -q >check.json
python3 - check.json <<'PY' || fail "check-only --json: $(cat check.json)"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["schema_version"] == 1 and j["check_only"] is True, j
assert 40 <= j["min_delay_s"] <= 50, j["min_delay_s"]
assert [h["seed_index"] for h in j["held_out"]] == [0, 1], j["held_out"]
assert all(h["conclusions"] == 1 and h["conclusions_holding"] in (0, 1) for h in j["held_out"])
PY

# --quiet: nothing on stderr. Without it and with stderr not a terminal: the per-generation
# lines but no progress bar (no carriage return, no ETA).
"$preylab" "${common[@]}" --seed 5 --quiet --threads 2 --out q >q.csv 2>q.err
[[ ! -s q.err ]] || fail "--quiet wrote to stderr: $(cat q.err)"
[[ -s q.csv ]] || fail "--quiet suppressed the requested output"
"$preylab" "${common[@]}" --seed 5 --threads 2 --out nq >/dev/null 2>nq.err
grep -q '^calibrate: generation 2: epsilon' nq.err || fail "no per-generation line on stderr"
grep -q $'\r' nq.err && fail "progress bar written to a stderr that is not a terminal"
grep -q 'ETA' nq.err && fail "progress bar written to a stderr that is not a terminal"
# On a terminal (script(1) gives a pseudo-terminal): the bar with the generation and its ETA.
if command -v script >/dev/null; then
  script -qec "'$preylab' ${common[*]} --seed 5 --threads 2 --out tty" /dev/null >tty.log
  grep -q 'calibrate generation 2 (of 0-2) \[' tty.log || fail "no progress bar on a terminal"
  grep -q 'evaluations .*ETA' tty.log || fail "the progress bar lacks evaluations and ETA"
  # One bar over the whole fit: its last count is every evaluation of every generation.
  total=$(awk -F, 'NR > 1 { s += $3 } END { print s }' tty/generations.csv)
  last=$(tr '\r' '\n' <tty.log | grep -o '[0-9]*/[0-9]* evaluations' | tail -1)
  [[ $last == "$total/$total evaluations" ]] ||
    fail "the bar ends at '$last', not at all $total evaluations of the fit"
  script -qec "'$preylab' ${common[*]} --seed 5 --threads 2 --quiet --out ttyq" /dev/null \
    >ttyq.log
  grep -q 'ETA' ttyq.log && fail "--quiet still drew the progress bar on a terminal"
  cmp one/posterior.csv tty/posterior.csv || fail "the progress bar changed the result"
else
  echo "cli_calibrate: script(1) missing, terminal progress bar not checked"
fi

# --out - is a usage error: the output is a folder.
expect_exit 1 "calibrate --out -" "$preylab" "${common[@]}" --seed 5 --quiet --out - \
  >/dev/null 2>dash.err
grep -q 'stdout cannot take one' dash.err || fail "calibrate --out - does not say why"
[[ -e ./- ]] && fail "calibrate --out - made a folder named -"

# --kernel: the previous kernel gives another posterior from the same seed; a bad name is a
# usage error.
"$preylab" "${common[@]}" --seed 5 --quiet --threads 2 --kernel silverman-n --out sn >/dev/null
cmp -s one/posterior.csv sn/posterior.csv && fail "--kernel silverman-n changed nothing"
expect_exit 1 "--kernel gaussian" "$preylab" "${common[@]}" --seed 5 --quiet --kernel gaussian \
  --out bad 2>kernel.err

# Rejected inputs: exit 2 with file:line.
printf '[[capture]]\nsize = 2\nprey_probability = 0.01\nlabella = 170.0\n' >bad.toml
expect_exit 2 "bad targets" "$preylab" calibrate --targets bad.toml --space space.toml --out bad \
  2>bad.err
grep -q 'bad.toml:4' bad.err || fail "bad targets: no file:line in: $(cat bad.err)"
[[ ! -e bad/posterior.csv ]] || fail "bad targets: partial output written"
printf '[search_timeout_s]\nlow = 100.0\nhigh = 300.0\n' >thesis.toml
expect_exit 2 "thesis parameter in the space" "$preylab" calibrate --targets targets.toml \
  --space thesis.toml --out bad 2>thesis.err
grep -q 'given by the thesis' thesis.err || fail "thesis parameter: unclear message"
echo "cli_calibrate: ok"
