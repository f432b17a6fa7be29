#!/usr/bin/env bash
# `preylab plan` end to end on sample_logs/ (ctest label "cli"): the plan proposes instances with
# sim runs and no lab run, every strategy on each; DIR/session.toml and DIR/instances/ are
# written (the instances byte-identical to the study's); --json carries the plan's fields; the
# skeleton is refused by `import --manifest` naming the placeholder RCX file, and imports once
# the files exist; the same seed gives the same plan; DIR rules, usage errors and --quiet.
# Usage: cli_plan_test.sh SOURCE_DIR path/to/preylab
set -uo pipefail
src=$1
preylab=$2
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
samples="$src/sample_logs"
p() { "$preylab" "$@"; }
# A JSON value by a Python expression over the document `d`.
# Fewer pseudo sessions where the forecast's numbers are not what is checked.
fast=(--replicates 20)
json() { python3 -c "import json, sys; d = json.load(open(sys.argv[1])); print($2)" "$1"; }

# The study of the README: both emulated lab sessions and the simulated campaign.
p import --study S.db --manifest "$samples/lab/4x0.01/session.toml" -q > /dev/null || fail "import lab 4x0.01"
p import --study S.db --manifest "$samples/lab/4x0.005/session.toml" -q > /dev/null || fail "import lab 4x0.005"
p import --study S.db "$samples/sim/" -q > /dev/null || fail "import sim"
hash_before=$(p ls --study S.db --json | json /dev/stdin 'd["provenance"]["study_content_hash"]')
[[ ${#hash_before} -eq 64 ]] || fail "no study content hash from ls --json: '$hash_before'"

# 1. The plan, as text.
p plan --study S.db --out plan > plan.txt 2> plan.err || fail "plan exit $?: $(cat plan.err)"
grep -q '^plan: the next lab session, 30 runs (2 setups x 3 strategies' plan.txt ||
  fail "plan headline: $(head -1 plan.txt)"
grep -q '^runs (setup strategy instance), in this order:' plan.txt || fail "no run list"
grep -q '^  overall: ' plan.txt || fail "no overall verdict line"
grep -q '^recommended: ' plan.txt || fail "no sim-runs recommendation"
grep -q '^manifest: plan/session.toml (30 runs' plan.txt || fail "manifest line: $(tail -1 plan.txt)"
[[ -f plan/session.toml ]] || fail "no plan/session.toml"
instances=$(ls plan/instances/*.instance 2> /dev/null | wc -l)
((instances == 10)) || fail "expected 10 instance files, found $instances"
for f in plan/instances/*.instance; do
  cmp -s "$f" "$samples/sim/instances/$(basename "$f")" ||
    fail "$f is not the study's instance byte for byte"
done
grep -q '^plan: 4 forecasts of 200 pseudo sessions' plan.err || fail "timing note: $(cat plan.err)"

# 2. --json: the fields, and the runs are what the plan promises.
p plan "${fast[@]}" --study S.db --out plan-json --json > plan.json 2> /dev/null || fail "plan --json exit $?"
for key in schema_version command provenance runs_per_cell setups runs forecast sim_runs files notes; do
  [[ $(json plan.json "'$key' in d") == True ]] || fail "plan --json has no $key"
done
[[ $(json plan.json 'd["schema_version"]') == 1 ]] || fail "schema_version"
[[ $(json plan.json 'd["command"]') == plan ]] || fail "command"
[[ $(json plan.json 'len(d["runs"])') == 30 ]] || fail "30 runs in --json"
[[ $(json plan.json '[o["sim_runs_per_cell"] for o in d["sim_runs"]["options"]]') == "[1, 2, 4, 8]" ]] ||
  fail "sim runs compared: $(json plan.json 'd["sim_runs"]["options"]')"
[[ $(json plan.json 'd["forecast"]["scopes"][-1]["scope"]') == overall ]] || fail "overall scope last"
[[ $(json plan.json 'all(s["chance_after_session"] is None or 0 <= s["chance_after_session"] <= 1 for s in d["forecast"]["scopes"])') == True ]] ||
  fail "chances in [0, 1]"
[[ $(json plan.json 'd["files"]["manifest"]') == plan-json/session.toml ]] || fail "files.manifest"
# Every planned instance is one without lab runs (sample_logs' lab sessions used 0-4), every
# strategy runs once on each.
[[ $(json plan.json 'all(int(r["instance_id"].split("-s")[1]) >= 5 for r in d["runs"])') == True ]] ||
  fail "a planned instance has lab runs already"
[[ $(json plan.json 'sorted(set(tuple(sorted(x["strategy"] for x in d["runs"] if (x["setup"], x["instance_id"]) == k)) for k in {(r["setup"], r["instance_id"]) for r in d["runs"]}))') == "[('alliance', 'labella', 'li')]" ]] ||
  fail "not every strategy on each planned instance"

# 3. The same seed gives the same plan; another seed other instances.
[[ $(json plan.json 'd["runs"]') == "$(p plan "${fast[@]}" --study S.db --out again --json -q | json /dev/stdin 'd["runs"]')" ]] ||
  fail "the same seed gave another plan"
[[ $(json plan.json 'd["runs"]') != "$(p plan "${fast[@]}" --study S.db --out other --seed 7 --json -q | json /dev/stdin 'd["runs"]')" ]] ||
  fail "another seed gave the same plan"
cmp -s plan/session.toml again/session.toml || fail "session.toml differs for the same seed"

# 4. The skeleton is refused by import until the RCX files exist, naming the placeholder file.
p import --study S.db --manifest plan/session.toml > import.out 2> import.err
rc=$?
[[ $rc -eq 2 ]] || fail "import of the skeleton: exit $rc, expected 2"
grep -q "robot 1's RCX file \"plan/FILL-IN/.*/robot-1.rcx\" cannot be read \[missing-file\]" import.err ||
  fail "the refusal does not name the placeholder: $(head -3 import.err)"
[[ $(p ls --study S.db --json | json /dev/stdin 'd["provenance"]["study_content_hash"]') == "$hash_before" ]] ||
  fail "the refused import changed the study"
# With the downloads in place (the sample's emulated ones stand in for the lab's) it imports.
python3 - "$samples" plan.json <<'PY' || fail "filling in the RCX files"
import json, os, shutil, sys
samples, plan = sys.argv[1], json.load(open(sys.argv[2]))
for r in plan["runs"]:
    for robot in range(1, r["colony_size"] + 1):
        source = f'{samples}/lab/{r["setup"]}/{r["strategy"]}/run-{r["block"] - 1:04d}/robot-{robot}.rcx'
        target = f'plan/FILL-IN/{r["setup"]}/{r["instance_id"]}/{r["strategy"]}/robot-{robot}.rcx'
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy(source, target)
PY
cp S.db F.db
p import --study F.db --manifest plan/session.toml > import.out 2> import.err ||
  fail "import of the filled-in skeleton: exit $?: $(head -3 import.err)"
grep -q '30 runs added' import.out || fail "filled-in import: $(cat import.out)"
# The next plan avoids the instances the session used.
p plan "${fast[@]}" --study F.db --out next --json -q > next.json || fail "plan after the session"
used=$(json plan.json 'sorted({r["instance_id"] for r in d["runs"]})')
[[ $(json next.json "sorted({r['instance_id'] for r in d['runs']} & set($used))") == "[]" ]] ||
  fail "the next plan reuses instances of the session"

# 5. The folder: a non-empty one is refused (exit 1, nothing written) unless --force.
p plan "${fast[@]}" --study S.db --out plan -q > /dev/null 2> err.txt
[[ $? -eq 1 ]] || fail "plan into a non-empty folder should exit 1"
grep -q -- '--force' err.txt || fail "the refusal does not mention --force: $(cat err.txt)"
p plan "${fast[@]}" --study S.db --out plan --force -q > /dev/null || fail "plan --force exit $?"
[[ -f plan/FILL-IN/4x0.01/$(json plan.json '[r for r in d["runs"] if r["setup"] == "4x0.01"][0]["instance_id"]')/labella/robot-1.rcx ]] ||
  fail "--force removed the lab's files"
touch a-file
p plan "${fast[@]}" --study S.db --out a-file -q > /dev/null 2>&1
[[ $? -eq 1 ]] || fail "--out naming a file should exit 1"
p plan "${fast[@]}" --study S.db --out - -q > /dev/null 2>&1
[[ $? -eq 1 ]] || fail "--out - should exit 1"

# 6. Options: setups, usage errors, --write-sim-design, --quiet.
p plan "${fast[@]}" --study S.db --out one --setup 4x0.01 --json -q > one.json || fail "plan --setup exit $?"
[[ $(json one.json 'len(d["runs"])') == 15 ]] || fail "--setup 4x0.01: 15 runs"
[[ $(json one.json 'd["forecast"]["covers_session"]') == False ]] || fail "covers_session with one setup"
p plan "${fast[@]}" --study S.db --out x --setup 6x0.02 -q > /dev/null 2> err.txt
[[ $? -eq 2 ]] || fail "--setup 6x0.02 should exit 2"
grep -q 'valid values: 4x0.005, 4x0.01' err.txt || fail "unknown setup message: $(cat err.txt)"
p plan "${fast[@]}" --study S.db --out x --setup 4by0.01 -q > /dev/null 2>&1
[[ $? -eq 1 ]] || fail "--setup 4by0.01 should exit 1"
p plan "${fast[@]}" --study S.db --out x --runs-per-cell 0 -q > /dev/null 2>&1
[[ $? -eq 1 ]] || fail "--runs-per-cell 0 should exit 1"
p plan "${fast[@]}" --study nosuch.db --out x -q > /dev/null 2>&1
[[ $? -eq 2 ]] || fail "a missing study should exit 2"
[[ ! -e x ]] || fail "a refused plan wrote its folder"
p plan "${fast[@]}" --study S.db --out design --write-sim-design --sim-runs-per-instance 4 > design.txt 2> design.err ||
  fail "--write-sim-design exit $?"
[[ ! -e design/sim-design.toml ]] || fail "a sim-design.toml that cannot name instances"
grep -q 'warning: --write-sim-design: no sim-design.toml written' design.err ||
  fail "no warning for --write-sim-design: $(cat design.err)"
grep -q '^sim runs: 4 sim runs per cell means 3 more .*cannot add runs on existing instances' design.txt ||
  fail "the plan does not explain the sim runs: $(grep '^sim runs' design.txt)"
p plan "${fast[@]}" --study S.db --out design-json --write-sim-design --sim-runs-per-instance 4 --json -q > design.json 2> /dev/null
[[ $(json design.json 'd["sim_runs"]["sim_design_written"]') == False ]] || fail "sim_design_written"
json design.json 'd["sim_runs"]["note"]' | grep -q 'cannot name instances' ||
  fail "the JSON does not explain the sim runs: $(json design.json 'd["sim_runs"]["note"]')"
p plan --study S.db --out quiet -q > quiet.txt 2> quiet.err || fail "plan -q exit $?"
[[ ! -s quiet.err ]] || fail "plan -q printed on stderr: $(cat quiet.err)"
diff <(sed 's|quiet/|plan/|g' quiet.txt) plan.txt > /dev/null ||
  fail "--quiet changed stdout"
p help plan > help.txt || fail "help plan"
grep -q '^Usage: preylab plan ' help.txt || fail "help plan usage"
p --help | grep -q '^  plan ' || fail "plan is not in preylab --help"

if ((failures > 0)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "cli_plan: all checks passed"
