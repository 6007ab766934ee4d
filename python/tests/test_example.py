import os
import subprocess
import sys

import cairn
from conftest import SOURCE_DIR

SCRIPT = SOURCE_DIR / "examples" / "python" / "optimize_and_plot.py"


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True,
                          env=dict(os.environ, MPLBACKEND="Agg"))


def test_example_optimizes_and_plots(tmp_path, manhattan):
    graph, _ = manhattan
    path = tmp_path / "manhattan.g2o"
    cairn.write_graph(graph, str(path))
    png = tmp_path / "plot.png"
    result = run(str(path), "--output", str(png))
    assert result.returncode == 0, result.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    optimized = graph.copy()
    cairn.optimize(optimized)
    assert f"-> {optimized.chi2():.6g} in" in result.stdout


def test_example_reports_a_bad_file(tmp_path):
    path = tmp_path / "broken.g2o"
    path.write_text("VERTEX_SE2 0 0 0\n")
    result = run(str(path), "--output", str(tmp_path / "x.png"))
    assert result.returncode != 0
    assert "broken.g2o:1" in result.stderr
    assert not (tmp_path / "x.png").exists()
