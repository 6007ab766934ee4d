import re

import numpy as np
import pytest

import cairn
from conftest import chain_se2

GOOD = """VERTEX_SE2 0 0 0 0
VERTEX_SE2 1 1 0 0
EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1
"""


def test_malformed_file_raises_with_file_and_line(tmp_path):
    path = tmp_path / "bad.g2o"
    path.write_text(GOOD + "EDGE_SE2 0 1 1 0 zero 1 0 0 1 0 1\n")
    with pytest.raises(cairn.InvalidArgumentError, match=r"bad\.g2o:4: EDGE_SE2") as error:
        cairn.read_graph(str(path))
    assert isinstance(error.value, ValueError)


@pytest.mark.parametrize("line, message", [
    ("EDGE_SE2 0 1 nan 0 0 1 0 0 1 0 1", "finite"),
    ("EDGE_SE2 0 1 1 0 0 -1 0 0 1 0 1", "positive definite"),
    ("EDGE_UNKNOWN 0 1", "unknown tag|EDGE_UNKNOWN"),
    ("EDGE_SE2 0 7 1 0 0 1 0 0 1 0 1", "7"),
])
def test_bad_lines_name_the_line(tmp_path, line, message):
    path = tmp_path / "g.g2o"
    path.write_text(GOOD + line + "\n")
    with pytest.raises(cairn.InvalidArgumentError, match="g.g2o:4") as error:
        cairn.read_graph(str(path))
    assert re.search(message, str(error.value))


def test_empty_and_missing_files(tmp_path):
    empty = tmp_path / "empty.g2o"
    empty.write_text("")
    with pytest.raises(cairn.Error, match="empty.g2o"):
        cairn.read_graph(str(empty))
    with pytest.raises(cairn.NotFoundError, match="missing.g2o: cannot open"):
        cairn.read_graph(str(tmp_path / "missing.g2o"))


def test_skip_unknown_tags():
    text = GOOD + "EDGE_UNKNOWN 0 1\n"
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.parse_graph(text, "x.g2o")
    graph = cairn.parse_graph(text, "x.g2o", skip_unknown_tags=True)
    assert graph.num_factors == 1


def test_read_report(tmp_path):
    path = tmp_path / "r.g2o"
    path.write_text(GOOD + "EDGE_WHAT 1 2\n")
    graph, report = cairn.read_graph_with_report(str(path), skip_unknown_tags=True)
    assert graph.num_vertices == 2
    assert report.skipped_lines == 1 and report.skipped_tags == ["EDGE_WHAT"]


def test_write_read_round_trip(tmp_path):
    graph = chain_se2(5)
    graph.set_estimate(3, [3.25, 0.5, 0.125])
    path = tmp_path / "out.g2o"
    cairn.write_graph(graph, str(path))
    again = cairn.read_graph(str(path))
    np.testing.assert_array_equal(again.poses(), graph.poses())
    assert again.num_factors == graph.num_factors
    assert cairn.g2o_string(graph) == path.read_text()


def test_write_into_missing_directory_raises_and_writes_nothing(tmp_path):
    with pytest.raises(cairn.IoError):
        cairn.write_graph(chain_se2(2), str(tmp_path / "no" / "such" / "dir.g2o"))
    assert not (tmp_path / "no").exists()


def test_bad_format_name():
    with pytest.raises(cairn.InvalidArgumentError, match="format"):
        cairn.parse_graph(GOOD, format="xml")
