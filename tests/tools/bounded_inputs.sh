#!/usr/bin/env bash
# Inputs whose naive handling is quadratic in memory, run under a 1.5 GB address-space limit
# (ulimit -v) so that a regression fails fast (std::bad_alloc) instead of exhausting the machine:
#  - cairn_evaluate matching two 20,000-pose TUM trajectories with --max_time_difference=1e9
#    (every pair in the window: 20,000^2 candidates, 9.6 GB, before the association streamed);
#  - cairn_analyze ranking one candidate set of 40,000 short edges on a 20,000-pose chain (a
#    dense 40,000^2 matrix, 12.8 GB, before large sets were refactorized);
#  - the same set with --max_factor_nonzeros too small: refused with a Status, exit 1.
#   bounded_inputs.sh BIN_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
enter_fresh_dir "$2"

awk 'BEGIN { for (i = 0; i < 20000; ++i) printf "%.3f %d %d 0 0 0 0 1\n", 0.1 * i, i, i % 10 }' > gt.tum
awk 'BEGIN { for (i = 0; i < 20000; ++i) printf "%.3f %d %.1f 0 0 0 0 1\n", 0.1 * i + 0.003, i, i % 10 + 0.1 }' \
  > estimate.tum
awk 'BEGIN { for (i = 0; i < 20000; ++i) printf "VERTEX_SE2 %d %d 0 0\n", i, i;
             for (i = 0; i + 1 < 20000; ++i) printf "EDGE_SE2 %d %d 1 0 0 100 0 0 100 0 1000\n", i, i + 1 }' \
  > chain.g2o
awk 'BEGIN { print "CANDIDATE short"; srand(1);
             for (k = 0; k < 40000; ++k) { i = int(rand() * 19990); printf "EDGE_SE2 %d %d 1 0 0 10 0 0 10 0 100\n", i, i + 2 + int(rand() * 3) } }' \
  > candidates.g2o

limit_kb=1500000
( ulimit -v $limit_kb
  "$bin/cairn_evaluate" --estimate=estimate.tum --groundtruth=gt.tum --max_time_difference=1e9 \
    --json=evaluate.json > evaluate.out )
[[ "$(field evaluate.json matched)" == 20000 ]] || { echo "matched: $(field evaluate.json matched)"; exit 1; }

( ulimit -v $limit_kb
  "$bin/cairn_analyze" --input=chain.g2o --candidates=candidates.g2o --json=analyze.json > analyze.out )
gain="$(sed -E 's/.*"d_opt_gain": *([-+0-9.eE]+).*/\1/' analyze.json)"
awk -v g="$gain" 'BEGIN { exit !(g > 0) }' || { echo "d_opt_gain: '$gain'"; exit 1; }

set +e
( ulimit -v $limit_kb
  "$bin/cairn_analyze" --input=chain.g2o --candidates=candidates.g2o --max_factor_nonzeros=1000 \
    > refused.out 2> refused.err )
code=$?
set -e
[[ $code -eq 1 ]] || { echo "refused: exit code $code"; cat refused.err; exit 1; }
grep -q "candidates: candidate set 'short': its 40000 edges make the factor" refused.err ||
  { echo "refused: unexpected message"; cat refused.err; exit 1; }
