import json
import subprocess

import pytest

import cairn
from conftest import BINARY_DIR, SOURCE_DIR, tool

PLUGIN = BINARY_DIR / "examples" / "custom_factor" / "planar_motion_plugin.so"
GRAPH = SOURCE_DIR / "examples" / "custom_factor" / "planar_loop.g2o"


def test_plugin_factor_reads_and_optimizes_like_the_tool(tmp_path):
    if not PLUGIN.is_file():
        pytest.skip("plugin not built (CAIRN_SHARED_LIBS=OFF)")
    registry = cairn.Registry()
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.read_graph(str(GRAPH), registry=registry)  # its tag is unknown without the plugin
    tags = registry.load_plugin(str(PLUGIN))
    assert "EDGE_SE3_PLANAR" in tags and "EDGE_SE3_PLANAR" in registry.factor_tags()
    graph = cairn.read_graph(str(GRAPH), registry=registry)
    assert graph.registry is registry
    summary = cairn.optimize(graph)
    json_path = tmp_path / "summary.json"
    subprocess.run([str(tool("cairn_optimize")), f"--plugins={PLUGIN}", f"--input={GRAPH}",
                    f"--summary_json={json_path}"], check=True, capture_output=True)
    assert summary.final_chi2 == pytest.approx(json.loads(json_path.read_text())["final_chi2"],
                                               rel=1e-6)


def test_bad_plugin_path_raises_naming_it(tmp_path):
    bogus = tmp_path / "not_a_plugin.so"
    bogus.write_text("nothing")
    with pytest.raises(cairn.Error, match="not_a_plugin.so"):
        cairn.load_plugin(str(bogus), cairn.Registry())
