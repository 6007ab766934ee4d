#!/usr/bin/env bash
# Ids beyond 2^53 (tests/tools/big_ids_loop.g2o: 4611686018427387911 to ...914, one double as
# ...904) stay exact integers in every output that names ids: cairn_optimize's g2o, summary JSON
# and covariances (vertices and pairs); cairn_analyze's JSON (anchors) and its table; and
# cairn_evaluate, whose timestamps would be the ids, refuses the g2o file at its line.
#   big_id_outputs.sh BIN_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
graph="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/big_ids_loop.g2o"
enter_fresh_dir "$2"
ids=(4611686018427387911 4611686018427387912 4611686018427387913 4611686018427387914)

# has_ids FILE: each id appears, and no rounded one (...904, ...920, or a float form) does.
has_ids() {
  local id
  for id in "${ids[@]}"; do
    grep -q "$id" "$1" || { echo "$1: id $id missing"; cat "$1"; exit 1; }
  done
  if grep -qE '4611686018427387(904|920)|4\.61168[0-9]*e\+?18' "$1"; then
    echo "$1: an id was rounded through a double"; cat "$1"; exit 1
  fi
}

"$bin/cairn_optimize" --input="$graph" --output=opt.g2o --output_kitti=opt.kitti \
  --summary_json=summary.json --covariances=cov.json \
  --covariance_pairs=4611686018427387911:4611686018427387913 >/dev/null
has_ids opt.g2o
has_ids cov.json
grep -q '"first": 4611686018427387911, "second": 4611686018427387913' cov.json ||
  { echo "cov.json: pair ids"; exit 1; }
if grep -qE '4611686018427387(904|920)|e\+?18' summary.json; then echo "summary.json: rounded id"; exit 1; fi

cat >candidates.g2o <<'CANDIDATES'
CANDIDATE diagonal
EDGE_SE2 4611686018427387911 4611686018427387913 1 1 3.1416 100 0 0 100 0 400
CANDIDATES
"$bin/cairn_analyze" --input="$graph" --anchors=3 --candidates=candidates.g2o --json=analysis.json \
  >analysis.txt
# Three anchors (the gauge vertex ...911 cannot be one), each a distinct id of the file, exact in
# the JSON and in the table.
anchors="$(grep -oE '"id": *[0-9]+' analysis.json | grep -oE '[0-9]+$' | sort -u)"
[[ "$(wc -l <<<"$anchors")" -eq 3 ]] || { echo "anchors: $anchors"; exit 1; }
for id in $anchors; do
  [[ " ${ids[*]} " == *" $id "* ]] || { echo "anchor id $id is not one of the file's"; exit 1; }
  grep -qE "^\| [0-9] \| $id \|" analysis.txt || { echo "analysis.txt: anchor $id"; exit 1; }
done

code=0
"$bin/cairn_evaluate" --estimate="$graph" --groundtruth="$graph" 2>evaluate.err >/dev/null || code=$?
[[ $code -eq 1 ]] || { echo "evaluate: exit code $code, expected 1"; exit 1; }
grep -q "big_ids_loop.g2o:3: VERTEX_SE2: vertex id 4611686018427387911 is beyond 2^53" evaluate.err ||
  { echo "evaluate:"; cat evaluate.err; exit 1; }
# cairn_plot draws such a graph (its SVG names no ids), also as its own ground truth (a g2o
# ground truth is drawn as a graph, in id order).
"$bin/cairn_plot" --input="$graph" --groundtruth="$graph" --output=plot.svg >/dev/null
grep -q '</svg>' plot.svg
echo "ok"
