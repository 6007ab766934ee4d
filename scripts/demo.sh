#!/usr/bin/env bash
# Set-up (scripts/setup.sh), then the main job on the embedded default: cairn_optimize
# optimizes a simulated noisy sphere, prints its summary and writes
#   build/demo_optimized.g2o   the optimized graph (g2o)
#   build/demo_summary.json    the summary as JSON
# Extra arguments are passed on to cairn_optimize (e.g. --solver=dogleg --verbose).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/setup.sh

echo
echo "== cairn_optimize (embedded default: simulated sphere) =="
build/examples/cairn_optimize --output=build/demo_optimized.g2o \
  --summary_json=build/demo_summary.json "$@"
echo
echo "== build/demo_summary.json =="
cat build/demo_summary.json
