#!/usr/bin/env bash
# cairn_analyze as a user runs it: a simulated city-block graph, optimized, with anchors and two
# candidate loop-closure sets. Passes when the JSON holds every key the tool promises, K anchors
# in pick order with a growing objective, the exact log-det between the bounds (rigorous for
# SE2), and the two-edge candidate set ranked above its single edge.
#   analyze_json.sh BIN_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
enter_fresh_dir "$2"

"$bin/cairn_simulate" --world=manhattan --poses=150 --seed=2 --output=sim.g2o
cat > candidates.g2o <<'CANDIDATES'
# two candidate trajectories' loop closures
CANDIDATE one closure
EDGE_SE2 10 120 0 0 0 100 0 0 100 0 400
CANDIDATE two closures
EDGE_SE2 10 120 0 0 0 100 0 0 100 0 400
EDGE_SE2 40 140 0 0 0 100 0 0 100 0 400
CANDIDATES
"$bin/cairn_analyze" --input=sim.g2o --optimize --anchors=3 --candidates=candidates.g2o --json=analysis.json

# "key": value (numbers only; the JSON is one line, with or without blanks after colons)
value() { sed -E "s/.*\"$1\": *([-+0-9.eE]+|null).*/\1/" analysis.json; }
for key in vertices edges t_optimality tree_connectivity tree_connectivity_translation \
           tree_connectivity_rotation d_opt_approx d_opt_lower d_opt_upper d_opt_exact; do
  v="$(value "$key")"
  [[ "$v" =~ ^[-+0-9.eE]+$ ]] || { echo "key $key missing or not a number: '$v'"; exit 1; }
done
[[ "$(value vertices)" == 150 ]] || { echo "vertices: $(value vertices)"; exit 1; }
awk -v l="$(value d_opt_lower)" -v a="$(value d_opt_approx)" -v e="$(value d_opt_exact)" \
    -v u="$(value d_opt_upper)" 'BEGIN { exit !(l <= a && a <= u && l <= e && e <= u) }' ||
  { echo "bounds: lower $(value d_opt_lower) approx $(value d_opt_approx) exact $(value d_opt_exact) upper $(value d_opt_upper)"; exit 1; }
# anchors: [{"id": N, "objective": X}, ...] with X increasing.
anchors="$(sed -E 's/.*"anchors": *\[([^]]*)\].*/\1/' analysis.json)"
objectives="$(grep -oE '"objective": *[-+0-9.eE]+' <<< "$anchors" | sed -E 's/.*: *//')"
[[ "$(wc -l <<< "$objectives")" -eq 3 ]] || { echo "anchors: $anchors"; exit 1; }
[[ "$(grep -oE '"id": *[0-9]+' <<< "$anchors" | wc -l)" -eq 3 ]] || { echo "anchor ids: $anchors"; exit 1; }
awk 'NR > 1 && $1 <= previous { exit 1 } { previous = $1 }' <<< "$objectives" ||
  { echo "objectives do not grow: $objectives"; exit 1; }
# candidates ranked: the two-closure set first.
first="$(sed -E 's/.*"candidates": *\[\{"name": *"([^"]*)".*/\1/' analysis.json)"
[[ "$first" == "two closures" ]] || { echo "first candidate: $first"; exit 1; }
