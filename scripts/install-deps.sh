#!/usr/bin/env bash
# Installs every Debian 12 package preylab needs to build and test. Idempotent.
# Usage: scripts/install-deps.sh [--with-peers]
#   --with-peers  also installs GNU R (coin) and SciPy, used only by bench/ to compare speed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  clang libclang-rt-14-dev clang-format clang-tidy universal-ctags
  qt6-base-dev qt6-base-dev-tools qt6-svg-dev qt6-qpa-plugins libgl-dev libpng-dev
  libboost-math-dev libeigen3-dev libcli11-dev libsqlite3-dev sqlite3
  nlohmann-json3-dev libtomlplusplus-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libssl-dev fonts-dejavu-core python3
  chromium
  slurm-wlm munge
  zsh groff-base man-db bash-completion desktop-file-utils shared-mime-info lintian
)
peers=(r-base-core r-cran-coin python3-scipy python3-numpy)

want=("${packages[@]}")
if [[ "${1:-}" == "--with-peers" ]]; then want+=("${peers[@]}"); fi

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#want[@]} packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
