#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine:
#   scripts/bootstrap.sh workbench   install what is missing, build (Release, Ninja), open the sample
#   scripts/bootstrap.sh test        install what is missing, build, run the whole test suite headless,
#                                    then the headless core tests again under ASan + UBSan
#   scripts/bootstrap.sh build       install what is missing and build
# Safe to run again: packages are installed only when missing, the build is incremental.
# Works as root and as a user with sudo (only apt-get runs through sudo).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
mode="${1:-workbench}"

# Debian 12 packages the build, the tests and the programs need.
packages=(
  build-essential cmake ninja-build pkg-config git
  qt6-base-dev qt6-base-dev-tools libgl-dev
  qt6-tools-dev qt6-tools-dev-tools qt6-l10n-tools qt6-translations-l10n
  libopencv-dev libeigen3-dev libbenchmark-dev
  libtorch-dev libopenblas0-openmp
  python3 python3-numpy python3-torch python3-yaml fonts-dejavu-core fonts-wqy-microhei
  slurmctld slurmd slurm-client munge
  libxml2-utils
  clang libclang-rt-14-dev
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "bootstrap: installing ${missing[*]}" >&2
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "bootstrap: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  [ -f build/release/build.ninja ] || cmake --preset release
  cmake --build --preset release -- -j"$(nproc)"
}

# The sanitizer build: only xtas_core and the tests that link nothing else (no torch).
sanitized_core_tests() {
  [ -f build/asan/build.ninja ] || cmake --preset asan
  cmake --build --preset asan -- -j"$(nproc)"
  ctest --preset asan
}

case "$mode" in
  workbench)
    install_missing
    build
    if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
      echo "bootstrap: built, but there is no display to open the workbench on." >&2
      echo "bootstrap: run it from a desktop session, or: xvfb-run build/release/app/xtas-workbench" >&2
      exit 1
    fi
    exec build/release/app/xtas-workbench "${@:2}"
    ;;
  test)
    install_missing
    build
    ctest --preset release "${@:2}"
    if [ $# -le 1 ]; then # a selection (-R ...) runs only that selection
      sanitized_core_tests
      scripts/fuzz.sh 10 # every fuzz target, 10 s each, from its seed corpus
    fi
    ;;
  build)
    install_missing
    build
    ;;
  *)
    echo "usage: scripts/bootstrap.sh [workbench|test|build]" >&2
    exit 2
    ;;
esac
