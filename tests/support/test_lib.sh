# Shared by the shell tests (source it; it sets nothing up by itself):
#   enter_scratch_dir        a fresh temporary folder, removed on exit, as the working folder
#   fail MESSAGE...          report and stop (exit 1)
#   expect_exit CODE WHAT CMD...  run CMD (stdout and stderr as the caller redirects them) and
#                            fail unless it exits with CODE; WHAT names the case
#   tiny_targets HELD_OUT_RUNS HELD_OUT_SEEDS
#                            the tiny calibration problem's targets (one 2x0.01 setup, labella
#                            and alliance, 900 s runs) on stdout
# Tests that count failures instead of stopping define their own fail before using the others.

enter_scratch_dir() {
  scratch_dir=$(mktemp -d)
  trap 'rm -rf "$scratch_dir"' EXIT
  cd "$scratch_dir" || exit 1
}

if ! declare -F fail >/dev/null; then
  fail() { echo "FAIL: $*" >&2; exit 1; }
fi

# The test's own stderr, for a failure reported while the caller redirects the command's.
exec {test_lib_stderr}>&2

expect_exit() {
  local expected=$1 what=$2 code=0
  shift 2
  "$@" || code=$?
  [[ $code -eq $expected ]] || fail "$what: exit $code, expected $expected" 2>&"$test_lib_stderr"
}

tiny_targets() {
  cat <<T
name = "tiny"
runs_per_cell = 2
held_out_runs = $1
held_out_seeds = $2
duration_s = 900
[[capture]]
size = 2
prey_probability = 0.01
labella = 70.0
alliance = 45.0
T
}
