import pytest

import cairn


def test_d_optimality_bounds_the_exact_value(manhattan):
    graph, _ = manhattan
    cairn.optimize(graph)
    d = cairn.d_optimality(graph)
    exact, dimension = cairn.exact_fisher_log_determinant(graph)
    assert dimension == d.dimension == 3 * (graph.num_vertices - 1)
    assert d.lower <= exact + 1e-6 and exact <= d.upper + 1e-6
    tau = cairn.tree_connectivity(graph)
    assert d.approximation == pytest.approx(2 * tau.translation + tau.rotation, rel=1e-9)
    assert cairn.t_optimality(graph) > 0


def test_select_anchors(manhattan):
    graph, _ = manhattan
    selection = cairn.select_anchors(graph, count=3)
    assert len(selection.ids) == 3 and len(set(selection.ids)) == 3
    objectives = [pick.objective for pick in selection.picks]
    assert selection.initial_objective < objectives[0] < objectives[1] < objectives[2]
    with pytest.raises(cairn.InvalidArgumentError, match="method"):
        cairn.select_anchors(graph, method="best")
    with pytest.raises(cairn.InvalidArgumentError, match="rule"):
        cairn.d_optimality(graph, rule="median")
