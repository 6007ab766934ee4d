import numpy as np
import pytest

import cairn


def test_build_levels_and_final_pass(manhattan):
    graph, _ = manhattan
    hierarchy = cairn.PoseHierarchy("se2", cairn.HierarchyOptions(levels=3))
    stats = hierarchy.build(graph)
    assert stats.new_vertices == graph.num_vertices
    assert hierarchy.num_levels == 3
    sizes = [hierarchy.num_nodes(k) for k in range(3)]
    assert sizes[0] == graph.num_vertices and sizes[0] > sizes[1] > sizes[2] > 0
    coarse = hierarchy.level(1)
    assert coarse.num_vertices == sizes[1]
    node, group, hops = hierarchy.groups(0)[10]
    assert hierarchy.ancestor_at(node, 1) == group
    assert node in hierarchy.group_members(0, group)
    batch = graph.copy()
    cairn.optimize(batch)
    summary = hierarchy.optimize_level0()
    assert summary.final_chi2 == pytest.approx(batch.chi2(), rel=1e-6)
    np.testing.assert_allclose(hierarchy.node_estimate(0, 10), hierarchy.level(0).estimate(10))
    covariances = hierarchy.level_covariances(1)
    assert len(covariances) == sizes[1]
    with pytest.raises(IndexError):
        hierarchy.level(3)


def test_online_updates():
    hierarchy = cairn.PoseHierarchy("se2")
    for i in range(20):
        hierarchy.add_vertex(i, [float(i), 0.0, 0.0])
        if i > 0:
            hierarchy.add_relative_pose(i - 1, i, [1.0, 0.0, 0.0], np.eye(3))
        stats = hierarchy.update()
        assert stats.new_vertices == 1
    assert hierarchy.num_nodes(0) == 20 and hierarchy.num_nodes(1) < 20
    assert hierarchy.options.levels == 3
    top = hierarchy.num_levels - 1
    node = hierarchy.level(top).vertex_ids()[-1]
    moved = hierarchy.node_estimate(top, node) + np.array([0.0, 1.0, 0.0])
    hierarchy.set_node_pose(top, node, moved)
    np.testing.assert_allclose(hierarchy.node_estimate(top, node), moved)
    stats = hierarchy.propagate_corrections()
    assert stats.groups_moved > 0
    with pytest.raises(ValueError):
        hierarchy.add_vertex(30, [0.0] * 7)
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.PoseHierarchy("se4")
