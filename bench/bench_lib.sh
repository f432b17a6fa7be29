# Shared by the bench drivers that run one benchmark binary into an output folder (source it
# from the repository root):
#   bench_prepare NAME TARGET DEFAULT_OUT [BUILD_DIR] [OUT] [-- options...]
#     sets build, out and bench (BUILD_DIR/bench/validation/TARGET, which must exist; default
#     build/release), makes OUT (default DEFAULT_OUT) and leaves the options in bench_options
#   bench_run OUTPUT_OPTIONS...
#     logs date, commit (with the count of modified tracked files) and the command to
#     OUT/log.txt and stdout, runs the bench with the options and OUTPUT_OPTIONS under
#     /usr/bin/time (stderr in OUT/stderr.txt) and appends the last lines of its stderr (the
#     timing) to the log

bench_prepare() {
  local name=$1 target=$2 default_out=$3
  shift 3
  build=${1:-build/release}
  out=${2:-$default_out}
  shift $(($# >= 2 ? 2 : $#))
  [[ "${1:-}" == "--" ]] && shift
  bench_options=("$@")
  bench="$build/bench/validation/$target"
  if [[ ! -x "$bench" ]]; then
    echo "$name: $bench not found; build the target $target" >&2
    exit 1
  fi
  mkdir -p "$out"
}

bench_run() {
  local dirty
  dirty=$(git status --porcelain --untracked-files=no 2>/dev/null | wc -l || echo 0)
  {
    echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)" \
      "($dirty tracked files modified in the work tree)"
    echo "command: $bench ${bench_options[*]} $*"
  } | tee "$out/log.txt"
  /usr/bin/time -f "wall %e s, user %U s" "$bench" "${bench_options[@]}" "$@" 2> "$out/stderr.txt"
  tr '\r' '\n' < "$out/stderr.txt" | tail -n 3 | tee -a "$out/log.txt"
}
