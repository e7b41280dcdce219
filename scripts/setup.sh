#!/usr/bin/env bash
# Set up magfold on Debian 12: install the Debian packages it needs (when missing) and
# build it into build/. Safe to run again: it only installs what is missing and rebuilds
# what changed. Run as root (or with sudo available).
#   scripts/setup.sh            # packages + release build in build/
#   BUILD_DIR=b CMAKE_ARGS=-DMF_SANITIZE=ON scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# Why each package is here:
#  build-essential cmake ninja-build pkg-config  compilers and the build
#  libxml2-dev        pattern files (XML, RelaxNG schema validation)
#  libcairo2-dev      plots and pictures (PNG, SVG)
#  libsuitesparse-dev CHOLMOD/UMFPACK for the finite-element engine
#  libopenblas0-serial  a fast single-threaded BLAS for SuiteSparse (no thread pool: see engine/CMakeLists.txt)
#  libgmsh-dev        meshing through the gmsh C API
#  libcgal-dev libgmp-dev libmpfr-dev  exact geometry (CGAL and its number types)
#  python3            the independent reference implementation used by the tests
#  clang libclang-rt-14-dev  libFuzzer targets in CI
pkgs=(build-essential cmake ninja-build pkg-config libxml2-dev libcairo2-dev libsuitesparse-dev
      libopenblas0-serial libgmsh-dev libcgal-dev libgmp-dev libmpfr-dev python3 clang libclang-rt-14-dev)
for f in scripts/packages-*.txt; do
  [ -f "$f" ] || continue
  while read -r p; do [ -n "$p" ] && [ "${p#\#}" = "$p" ] && pkgs+=("$p"); done < "$f"
done

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build="${BUILD_DIR:-build}"
# shellcheck disable=SC2086
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}" ${CMAKE_ARGS:-} >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" ${BUILD_TARGETS:+--target $BUILD_TARGETS} -- -j"$(nproc)"
