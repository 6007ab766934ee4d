#!/usr/bin/env bash
# The hierarchy through the tools: on simulated graphs (2D Manhattan world, 3D sphere),
# cairn_optimize --solver=hierarchical with the final level-0 pass reaches the batch optimum
# (chi2 within 1e-6 relative of --solver=lm) and without it stays at or above it;
# cairn_bench_online --max_steps writes JSON with every documented key (p99 within the max) and its final pass
# reaches the batch chi2; cairn_plot --hierarchy_levels=3 draws a legend entry per level.
#   hierarchy_tools.sh BIN_DIR BENCH_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
bench="$2"
enter_fresh_dir "$3"

"$bin/cairn_simulate" --world=manhattan --poses=300 --seed=5 --output=planar.g2o
"$bin/cairn_simulate" --world=sphere --poses=400 --seed=5 --output=sphere.g2o
for graph in planar sphere; do
  "$bin/cairn_optimize" --input=$graph.g2o --init=chordal --solver=lm --summary_json=${graph}_lm.json
  "$bin/cairn_optimize" --input=$graph.g2o --init=chordal --solver=hierarchical --summary_json=${graph}_h.json
  "$bin/cairn_optimize" --input=$graph.g2o --init=chordal --solver=hierarchical --hierarchy_final_pass=false \
    --allow_no_convergence --summary_json=${graph}_top.json  # top-down only: not CONVERGENCE
  lm="$(field ${graph}_lm.json final_chi2)"
  hier="$(field ${graph}_h.json final_chi2)"
  top="$(field ${graph}_top.json final_chi2)"
  grep -q '"solver": *"hierarchical"' ${graph}_h.json
  echo "$graph: chi2 lm $lm, hierarchical with final pass $hier, top-down only $top"
  awk -v l="$lm" -v h="$hier" -v t="$top" \
    'BEGIN { d = h - l; if (d < 0) d = -d; exit !(d <= 1e-6 * l && t >= l * (1 - 1e-9)) }'
done

"$bench/cairn_bench_online" --input=planar.g2o --max_steps=200 --baseline=true --json=online.json
for key in dataset steps avg_step_ms std_step_ms max_step_ms total_seconds chi2_without_final_pass \
           chi2_with_final_pass batch_chi2 baseline_avg_step_ms baseline_max_step_ms avg_step_cpu_ms \
           max_step_cpu_ms p99_step_ms p99_step_cpu_ms; do
  grep -q "\"$key\": *[^ ,}]" online.json || { echo "online.json lacks $key"; exit 1; }
done
test "$(field online.json steps)" = 200
# The 99th percentile lies within [0, max], wall and CPU.
awk -v p="$(field online.json p99_step_ms)" -v m="$(field online.json max_step_ms)" \
    -v pc="$(field online.json p99_step_cpu_ms)" -v mc="$(field online.json max_step_cpu_ms)" \
  'BEGIN { exit !(p >= 0 && p <= m && pc >= 0 && pc <= mc) }'
with="$(field online.json chi2_with_final_pass)"
batch="$(field online.json batch_chi2)"
without="$(field online.json chi2_without_final_pass)"
echo "online replay: chi2 without final pass $without, with $with, batch $batch"
awk -v w="$with" -v b="$batch" -v o="$without" \
  'BEGIN { d = w - b; if (d < 0) d = -d; exit !(d <= 1e-6 * b && o >= b * (1 - 1e-9)) }'

"$bin/cairn_plot" --input=planar.g2o --hierarchy_levels=3 --output=levels.svg
for k in 0 1 2; do grep -q "level $k: " levels.svg || { echo "levels.svg lacks level $k"; exit 1; }; done
head -c 4 levels.svg | grep -q '<svg'
tail -c 7 levels.svg | grep -q '</svg>'
