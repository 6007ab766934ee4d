#!/usr/bin/env bash
# End to end through the tools as a user runs them: simulate a graph with ground truth, optimize
# it from a chordal guess with a plot, evaluate against the truth, plot over the TUM ground
# truth; optimize it in cycle space too. Passes when every step succeeds, the optimized ATE is
# well below the odometry's and cycle space reaches the same chi2 with its loops closed.
#   tool_pipeline.sh BIN_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
enter_fresh_dir "$2"

"$bin/cairn_simulate" --world=manhattan --poses=400 --rotation_sigma=0.05 --seed=3 --output=sim.g2o
"$bin/cairn_optimize" --input=sim.g2o --init=chordal --output=opt.g2o --plot=opt.svg --summary_json=opt.json
"$bin/cairn_optimize" --input=sim.g2o --solver=cycle --output=cycle.g2o --summary_json=cycle.json
"$bin/cairn_evaluate" --estimate=sim.g2o --groundtruth=sim_gt.g2o --json=odometry.json
"$bin/cairn_evaluate" --estimate=opt.g2o --groundtruth=sim_gt.tum --json=optimized.json \
  --write_aligned=aligned.tum
"$bin/cairn_plot" --input=opt.g2o --groundtruth=sim_gt.tum --output=truth.svg

ate() { field "$1" ate_rmse; }

# Cycle space reaches the vertex-space optimum with every loop closed.
vertex_chi2="$(field opt.json final_chi2)"
cycle_chi2="$(field cycle.json final_chi2)"
echo "chi2: vertex space $vertex_chi2, cycle space $cycle_chi2 ($(field cycle.json loops) loops)"
awk -v v="$vertex_chi2" -v c="$cycle_chi2" -v r="$(field cycle.json max_loop_residual)" \
  'BEGIN { d = v - c; if (d < 0) d = -d; exit !(d <= 1e-6 * v && r <= 1e-9) }'

odometry_ate="$(ate odometry.json)"
optimized_ate="$(ate optimized.json)"
echo "ATE rmse: odometry $odometry_ate m, optimized $optimized_ate m"
awk -v o="$odometry_ate" -v p="$optimized_ate" 'BEGIN { exit !(p < 0.25 * o && p < 0.2) }'
for svg in opt.svg truth.svg; do
  head -c 4 "$svg" | grep -q '<svg'
  tail -c 7 "$svg" | grep -q '</svg>'
done
test -s aligned.tum
