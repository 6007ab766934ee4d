#!/usr/bin/env bash
# A run whose last output cannot be written (/dev/full: the open succeeds, the write fails with
# ENOSPC) exits 1 and leaves none of its other outputs as new files, no temporary either, and a
# file it would have replaced keeps its old content: cairn_simulate, cairn_evaluate,
# cairn_optimize.
#   outputs_all_or_none.sh BIN_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
enter_fresh_dir "$2"

# expect_failed_run NAME COMMAND...: exit 1, and the folder holds what it held before.
expect_failed_run() {
  local name="$1" before after code=0
  shift
  before="$(ls -A | sort)"
  "$@" >/dev/null 2>"$name.err" || code=$?
  rm -f "$name.err"
  after="$(ls -A | sort)"
  [[ $code -eq 1 ]] || { echo "$name: exit code $code, expected 1"; exit 1; }
  [[ "$before" == "$after" ]] || { echo "$name: left behind: $(comm -13 <(echo "$before") <(echo "$after"))"; exit 1; }
}

expect_failed_run simulate "$bin/cairn_simulate" --world=manhattan --poses=50 --output=sim.g2o \
  --groundtruth=sim_gt.g2o --groundtruth_tum=/dev/full

"$bin/cairn_simulate" --world=manhattan --poses=50 --output=sim.g2o >/dev/null
expect_failed_run evaluate "$bin/cairn_evaluate" --estimate=sim.g2o --groundtruth=sim_gt.g2o \
  --write_aligned=aligned.tum --json=/dev/full

echo old >opt.g2o
expect_failed_run optimize "$bin/cairn_optimize" --input=sim.g2o --output=opt.g2o --output_tum=opt.tum \
  --output_kitti=opt.kitti --covariances=cov.json --plot=opt.svg --summary_json=/dev/full
[[ "$(cat opt.g2o)" == old ]] || { echo "optimize: opt.g2o was replaced"; exit 1; }

# The same runs with a writable last output write everything.
"$bin/cairn_optimize" --input=sim.g2o --output=opt.g2o --output_tum=opt.tum --summary_json=s.json >/dev/null
test -s opt.tum && test -s s.json && [[ "$(cat opt.g2o)" != old ]]
echo "ok"
