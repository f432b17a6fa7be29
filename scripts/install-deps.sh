#!/usr/bin/env bash
# Installs the Debian 12 packages one job needs, and nothing more. Idempotent.
# Usage: scripts/install-deps.sh [JOB] [--with-peers]
#   JOB  demo  compilers, CMake and the libraries `preylab` links (Qt 6 base/SVG, Boost.Math,
#              Eigen, CLI11, SQLite, OpenSSL, nlohmann-json, toml++) and one font for figures
#        test  (default) demo + GoogleTest, Google Benchmark, Chromium (report test), Slurm and
#              munge (job-array test), zsh, bash-completion, man-db and groff (help tests),
#              lintian, desktop-file-utils and shared-mime-info (package test), sqlite3
#        ci    test + clang 14 with its sanitizer runtime, clang-format, clang-tidy and
#              universal-ctags (ASan lane and lint lane)
#   --with-peers  also GNU R (coin) and SciPy, used only by bench/ to compare speed.
# apt's output goes to a log file (path printed on failure); set PREYLAB_LOG_DIR to move it.
set -euo pipefail

job=test
peers_wanted=0
for arg in "$@"; do
  case "$arg" in
    demo | test | ci) job=$arg ;;
    --with-peers) peers_wanted=1 ;;
    *) echo "install-deps: unknown argument '$arg' (expected demo, test, ci or --with-peers)" >&2
       exit 2 ;;
  esac
done

demo_packages=(
  build-essential cmake ninja-build pkg-config ca-certificates
  qt6-base-dev qt6-base-dev-tools qt6-svg-dev qt6-qpa-plugins libgl-dev libpng-dev
  libboost-math-dev libeigen3-dev libcli11-dev libsqlite3-dev
  nlohmann-json3-dev libtomlplusplus-dev libssl-dev fonts-dejavu-core
)
test_packages=(
  git python3 sqlite3
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  chromium
  slurm-wlm munge
  zsh groff-base man-db bash-completion desktop-file-utils shared-mime-info lintian
)
ci_packages=(clang libclang-rt-14-dev clang-format clang-tidy universal-ctags)
peers=(r-base-core r-cran-coin python3-scipy python3-numpy)

want=("${demo_packages[@]}")
if [[ $job == test || $job == ci ]]; then want+=("${test_packages[@]}"); fi
if [[ $job == ci ]]; then want+=("${ci_packages[@]}"); fi
if ((peers_wanted)); then want+=("${peers[@]}"); fi

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps ($job): all ${#want[@]} packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; fi
log_dir=${PREYLAB_LOG_DIR:-${TMPDIR:-/tmp}}
log="$log_dir/preylab-install-deps.log"
echo "install-deps ($job): installing ${#missing[@]} packages (log: $log)"
if ! { $SUDO apt-get update -qq &&
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"; } > "$log" 2>&1; then
  tail -n 20 "$log" >&2
  echo "install-deps: apt-get failed; the whole log is $log" >&2
  exit 1
fi
echo "install-deps ($job): done"
