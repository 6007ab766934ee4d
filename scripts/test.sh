#!/usr/bin/env bash
# Set-up (scripts/setup.sh), then every test of the build in build/ through CTest.
# Extra arguments are passed on to ctest (e.g. -R g2o_io).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/setup.sh

ctest --test-dir build --output-on-failure -j2 "$@"
