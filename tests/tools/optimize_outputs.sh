#!/usr/bin/env bash
# cairn_optimize's trajectory outputs and its exit code without convergence. --output_tum reads
# back (through cairn_evaluate's ReadTrajectory) as the optimized graph's poses; --output_kitti
# holds each TUM pose's rotation matrix and translation; the JSON carries schema_version and
# converged; a run capped before convergence exits 3 with its outputs written, 0 with
# --allow_no_convergence.
#   optimize_outputs.sh BIN_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
enter_fresh_dir "$2"

"$bin/cairn_simulate" --world=manhattan --poses=200 --seed=5 --output=sim.g2o
"$bin/cairn_optimize" --input=sim.g2o --output=opt.g2o --output_tum=opt.tum --output_kitti=opt.kitti \
  --summary_json=opt.json
[[ "$(field opt.json schema_version)" == 1 && "$(field opt.json converged)" == true ]]

# The TUM file is the graph's poses: zero ATE against the g2o output, matched by id = timestamp.
"$bin/cairn_evaluate" --estimate=opt.tum --groundtruth=opt.g2o --match=timestamp \
  --max_time_difference=0 --alignment=none --json=eval.json
[[ "$(field eval.json matched)" == 200 ]]
awk -v e="$(field eval.json ate_rmse)" 'BEGIN { exit !(e < 1e-9) }'

# KITTI line k: R(q) and t of the k-th TUM pose, row-major [R | t].
[[ $(wc -l <opt.kitti) -eq 200 ]]
grep -v '^#' opt.tum | paste -d ' ' - opt.kitti | awk '
  NF != 20 { print "line " NR ": " NF " fields"; bad = 1; exit }
  {
    x = $5; y = $6; z = $7; w = $8
    r[1] = 1 - 2*(y*y + z*z); r[2] = 2*(x*y - z*w);     r[3] = 2*(x*z + y*w);     r[4] = $2
    r[5] = 2*(x*y + z*w);     r[6] = 1 - 2*(x*x + z*z); r[7] = 2*(y*z - x*w);     r[8] = $3
    r[9] = 2*(x*z - y*w);     r[10] = 2*(y*z + x*w);    r[11] = 1 - 2*(x*x + y*y); r[12] = $4
    for (i = 1; i <= 12; ++i) {
      d = r[i] - $(8 + i); if (d < 0) d = -d
      if (d > 1e-12) { print "line " NR ", number " i ": " $(8 + i) " vs " r[i]; bad = 1; exit }
    }
  }
  END { exit bad }'

# Capped before convergence: exit 3, every output written, converged false.
code=0
"$bin/cairn_optimize" --input=sim.g2o --init=file --max_iterations=1 --output=capped.g2o \
  --output_tum=capped.tum --summary_json=capped.json 2>capped.err >/dev/null || code=$?
[[ $code -eq 3 ]] || { echo "capped run: exit code $code, expected 3"; exit 1; }
grep -q "stopped without converging" capped.err
test -s capped.g2o && test -s capped.tum
[[ "$(field capped.json converged)" == false ]]
"$bin/cairn_optimize" --input=sim.g2o --init=file --max_iterations=1 --allow_no_convergence >/dev/null
echo "ok"
