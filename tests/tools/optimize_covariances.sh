#!/usr/bin/env bash
# cairn_optimize's answers beyond the map: --covariances with --covariance_pairs on a simulated
# graph. Passes when the summary says it converged and how long the covariances took, and the
# covariance file holds every vertex (the gauge's block zero) and each pair whose diagonal blocks
# are the two vertices' marginals and whose whole matrix is symmetric positive definite.
#   optimize_covariances.sh BIN_DIR SCRATCH_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/tool_test_lib.sh"
bin="$1"
enter_fresh_dir "$2"

"$bin/cairn_simulate" --world=manhattan --poses=300 --seed=4 --output=sim.g2o
"$bin/cairn_optimize" --input=sim.g2o --covariances=cov.json --covariance_pairs=3:250,10:11 \
  --summary_json=summary.json
test "$(field summary.json converged)" = true
awk -v s="$(field summary.json covariance_seconds)" 'BEGIN { exit !(s > 0) }'

# Debian's python3 (with python3-numpy from the set-up) before another one on PATH.
python=/usr/bin/python3
[[ -x "$python" ]] || python=python3
"$python" - <<'PY'
import json
import numpy as np
doc = json.load(open("cov.json"))
marginal = {v["id"]: np.array(v["covariance"]) for v in doc["vertices"]}
assert len(marginal) == 300, len(marginal)
gauges = [v["id"] for v in doc["vertices"] if v["gauge"]]
assert gauges == [0] and not marginal[0].any(), gauges
pairs = doc["pairs"]
assert [(p["first"], p["second"]) for p in pairs] == [(3, 250), (10, 11)], pairs
for p in pairs:
    c = np.array(p["covariance"])
    assert c.shape == (6, 6), c.shape
    assert np.allclose(c, c.T, rtol=0, atol=1e-12 * abs(c).max())
    assert np.linalg.eigvalsh(c).min() > 0
    for block, vertex in ((c[:3, :3], p["first"]), (c[3:, 3:], p["second"])):
        assert np.allclose(block, marginal[vertex], rtol=1e-9, atol=0), vertex
print("covariances: %d vertices, %d pairs" % (len(marginal), len(pairs)))
PY
