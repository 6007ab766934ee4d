#!/usr/bin/env bash
# cairn_optimize --robust=auto on a simulated graph with a third of its loop closures wrong
# (cairn_simulate --outlier_ratio appends them last): every planted closure is in the summary's
# rejected_factors (and the plot's rejected layer), and the result is the optimum of the graph
# without them.
#   optimize_robust_auto.sh BIN_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
enter_fresh_dir "$2"

"$bin/cairn_simulate" --world=manhattan --poses=300 --seed=4 --output=clean.g2o
"$bin/cairn_simulate" --world=manhattan --poses=300 --seed=4 --outlier_ratio=0.33 --output=planted.g2o
edges() { grep -c '^EDGE' "$1"; }
clean_edges=$(edges clean.g2o)
planted_edges=$(edges planted.g2o)
(( planted_edges > clean_edges ))

"$bin/cairn_optimize" --input=clean.g2o --output=clean_opt.g2o --summary_json=clean.json >/dev/null
"$bin/cairn_optimize" --input=planted.g2o --robust=auto --output=auto_opt.g2o \
  --summary_json=auto.json --plot=auto.svg >auto.out
grep -q '^consistency ' auto.out
grep -q '^loop closures ' auto.out
[[ "$(field auto.json converged)" == true ]]
# The planted closures are the factors clean_edges.. planted_edges - 1 (0-based).
rejected=$(sed -E 's/.*"rejected_factors": *\[([^]]*)\].*/\1/' auto.json | tr ',' '\n')
for ((f = clean_edges; f < planted_edges; ++f)); do
  grep -qx " *$f *" <<<"$rejected" || { echo "planted factor $f was kept"; exit 1; }
done
# The same optimum as the clean graph's: the kept chi2 equals the clean one to 1e-6.
awk -v a="$(field auto.json kept_chi2)" -v c="$(field clean.json final_chi2)" \
  'BEGIN { d = a - c; if (d < 0) d = -d; exit !(d <= 1e-6 * c) }' ||
  { echo "kept chi2 $(field auto.json kept_chi2) vs clean $(field clean.json final_chi2)"; exit 1; }
# --reject_inconsistent: the pairwise check alone keeps the supported closures; every planted
# one is rejected.
"$bin/cairn_optimize" --input=planted.g2o --reject_inconsistent --summary_json=pairwise.json \
  >pairwise.out
[[ "$(field pairwise.json converged)" == true ]]
[[ "$(field pairwise.json reject_inconsistent)" == true ]]
# One solve (a single session: no ties to add), keeping exactly the supported closures.
grep -q '; 0 more solves$' pairwise.out
supported=$(sed -nE 's/^consistency .* ([0-9]+) loop closures supported.*/\1/p' pairwise.out)
[[ "$(field pairwise.json kept_closures)" == "$supported" ]]
pairwise=$(sed -E 's/.*"rejected_factors": *\[([^]]*)\].*/\1/' pairwise.json | tr ',' '\n')
[[ -n "$(tr -d ' ' <<<"$pairwise")" ]] || { echo "--reject_inconsistent rejected nothing"; exit 1; }
for ((f = clean_edges; f < planted_edges; ++f)); do
  grep -qx " *$f *" <<<"$pairwise" || { echo "--reject_inconsistent kept planted factor $f"; exit 1; }
done
# The plot draws the rejected closures in their own layer.
grep -q '>optimized: rejected</text>' auto.svg
echo "ok"
