#!/usr/bin/env bash
# cairn_optimize with a factor plugin, as the README runs it: the example plugin's planar-motion
# factor must bring examples/custom_factor/planar_loop.g2o back to the floor (every |z| < 1 cm),
# while the same file optimized without it (its lines skipped) stays up to ~0.32 m off it. The
# plotter reads the result with the plugin and refuses it, naming the tag, without.
#   optimize_with_plugin.sh CAIRN_OPTIMIZE PLUGIN INPUT SCRATCH_DIR (cairn_plot beside cairn_optimize)
set -euo pipefail
optimize="$1"
plugin="$2"
input="$3"
dir="$4"
rm -rf "$dir"
mkdir -p "$dir"

"$optimize" --plugins="$plugin" --input="$input" --output="$dir/with_plugin.g2o" \
  --summary_json="$dir/with_plugin.json"
"$optimize" --skip_unknown_tags --input="$input" --output="$dir/without_plugin.g2o"

# Largest |z| over the VERTEX_SE3:QUAT lines (fields: tag id x y z qx qy qz qw).
max_height() {
  awk '$1 == "VERTEX_SE3:QUAT" { z = $5 < 0 ? -$5 : $5; if (z > m) m = z } END { printf "%.6f", m }' "$1"
}
with="$(max_height "$dir/with_plugin.g2o")"
without="$(max_height "$dir/without_plugin.g2o")"
# The output keeps the plugin's lines: the tag round-trips through the writer.
planar_lines="$(grep -c '^EDGE_SE3_PLANAR ' "$dir/with_plugin.g2o")"
echo "max |z|: with the plugin ${with} m, without ${without} m; ${planar_lines} EDGE_SE3_PLANAR lines written"
grep -q '"termination": *"CONVERGENCE"' "$dir/with_plugin.json"
awk -v w="$with" -v o="$without" -v n="$planar_lines" 'BEGIN { exit !(w < 0.01 && o > 0.3 && n == 16) }'

plot="$(dirname "$optimize")/cairn_plot"
"$plot" --plugins="$plugin" --input="$dir/with_plugin.g2o" --output="$dir/with_plugin.svg"
tail -c 7 "$dir/with_plugin.svg" | grep -q '</svg>'
if "$plot" --input="$dir/with_plugin.g2o" --output="$dir/without.svg" 2> "$dir/plot_error.txt"; then
  echo "cairn_plot read EDGE_SE3_PLANAR without the plugin" >&2
  exit 1
fi
grep -q 'EDGE_SE3_PLANAR' "$dir/plot_error.txt"
