#!/usr/bin/env bash
# Set-up: installs the Debian packages cairn needs (only those missing), then configures a
# Release build in build/ and builds it with two jobs. Safe to run again: an up-to-date tree
# does no apt work and rebuilds nothing. Works from any directory.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

# ---------------------------------------------------------------------------------------------
# Debian packages needed to build and test cairn. Add packages here (one per line).
CAIRN_PACKAGES=(
  cmake
  g++
  make
  libceres-dev
  libsuitesparse-dev
  libeigen3-dev
  libgoogle-glog-dev
  libgflags-dev
  libgtest-dev
  libgmock-dev
  libbenchmark-dev
  nlohmann-json3-dev
  python3
  python3-numpy
  python3-dev
  python3-pybind11
  pybind11-dev
  python3-pytest
  python3-matplotlib
)
# ---------------------------------------------------------------------------------------------

scripts/ensure_packages.sh "${CAIRN_PACKAGES[@]}"

# Every option is given explicitly, so a build/ configured by hand earlier (say with tests off)
# comes back to the one configuration the demo and the tests expect.
# ccache, when the machine has it (set-up does not install it), makes rebuilds of other
# checkouts cheap: paths under the checkout are hashed relative to it.
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
# The Python module is built for Debian's interpreter, the one apt installs numpy and pybind11 for
# (not whatever python3 comes first on PATH).
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCAIRN_BUILD_TESTS=ON -DCAIRN_BUILD_EXAMPLES=ON \
  -DCAIRN_BUILD_BENCHMARKS=ON -DCAIRN_BUILD_FUZZERS=OFF -DCAIRN_SANITIZE=OFF -DCAIRN_SHARED_LIBS=ON \
  -DCAIRN_BUILD_PYTHON=ON -DPython3_EXECUTABLE=/usr/bin/python3 "${launcher[@]}"
cmake --build build --parallel 2
