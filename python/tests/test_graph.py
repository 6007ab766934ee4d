import copy

import numpy as np
import pytest

import cairn
from conftest import chain_se2


def test_poses_shape_se2_and_ids_in_insertion_order():
    graph = cairn.PoseGraph()
    for i in (5, 2, 9):
        graph.add_pose(i, [i, 2.0 * i, 0.1])
    poses = graph.poses()
    assert poses.shape == (3, 3)
    assert graph.pose_ids() == [5, 2, 9]
    np.testing.assert_allclose(poses[1], [2.0, 4.0, 0.1])


def test_poses_shape_se3_normalizes_quaternion():
    graph = cairn.PoseGraph()
    graph.add_pose(0, [0, 0, 0, 0, 0, 0, 2.0])
    graph.add_pose(1, [1, 2, 3, 0, 0, 1, 1])
    poses = graph.poses()
    assert poses.shape == (2, 7)
    np.testing.assert_allclose(poses[0, 3:], [0, 0, 0, 1])
    np.testing.assert_allclose(np.linalg.norm(poses[1, 3:]), 1.0)


def test_landmarks_are_not_poses():
    graph = cairn.PoseGraph()
    graph.add_pose(0, [0, 0, 0])
    graph.add_vertex(1, "VERTEX_XY", [1.0, 2.0])
    assert graph.poses().shape == (1, 3)
    np.testing.assert_allclose(graph.estimate(1), [1.0, 2.0])
    assert graph.vertex_tag(1) == "VERTEX_XY"


def test_mixed_pose_kinds_raise():
    graph = cairn.PoseGraph()
    graph.add_pose(0, [0, 0, 0])
    graph.add_pose(1, [0, 0, 0, 0, 0, 0, 1])
    with pytest.raises(cairn.FailedPreconditionError, match="SE2 and SE3"):
        graph.poses()


def test_bad_additions_raise_and_change_nothing():
    graph = chain_se2(3)
    with pytest.raises(ValueError, match="3 values"):
        graph.add_pose(7, [1.0, 2.0])
    with pytest.raises(cairn.InvalidArgumentError, match="duplicate|already"):
        graph.add_pose(0, [0, 0, 0])
    with pytest.raises(cairn.InvalidArgumentError, match="finite"):
        graph.add_pose(8, [np.nan, 0, 0])
    with pytest.raises(cairn.InvalidArgumentError, match="positive definite"):
        graph.add_relative_pose(0, 2, [2, 0, 0], -np.eye(3))
    with pytest.raises(cairn.InvalidArgumentError, match="missing vertex 42"):
        graph.add_relative_pose(0, 42, [2, 0, 0], np.eye(3))
    with pytest.raises(cairn.InvalidArgumentError, match="unknown"):
        graph.add_factor(cairn.Factor("EDGE_NOPE", [0, 1], [1, 0, 0], np.eye(3)))
    with pytest.raises(cairn.NotFoundError):
        graph.estimate(99)
    assert graph.num_vertices == 3 and graph.num_factors == 2


def test_non_real_arrays_are_refused():
    graph = cairn.PoseGraph()
    with pytest.raises(ValueError, match="real numbers"):
        graph.add_pose(0, np.array([1 + 2j, 0, 0]))
    with pytest.raises(ValueError, match="real numbers"):
        graph.add_pose(0, np.array([True, False, True]))
    with pytest.raises(ValueError, match="1-D"):
        graph.add_pose(0, np.zeros((3, 1)))
    with pytest.raises(ValueError, match="1-D"):
        graph.add_pose(0, ["a", "b", "c"])
    assert graph.num_vertices == 0


def test_error_hierarchy_matches_python_conventions():
    assert issubclass(cairn.InvalidArgumentError, ValueError)
    assert issubclass(cairn.NotFoundError, LookupError)
    assert issubclass(cairn.IoError, OSError)
    for error in (cairn.InvalidArgumentError, cairn.NotFoundError, cairn.IoError,
                  cairn.FailedPreconditionError, cairn.InternalError):
        assert issubclass(error, cairn.Error)


def test_set_estimate_fixed_copy_and_chi2():
    graph = chain_se2(3)
    assert graph.chi2() == pytest.approx(0.0)
    clone = copy.deepcopy(graph)
    graph.set_estimate(2, [2.5, 0.0, 0.0])
    assert graph.chi2() == pytest.approx(0.25)
    np.testing.assert_allclose(graph.factor_chi2s(), [0.0, 0.25])
    assert clone.chi2() == pytest.approx(0.0)  # the copy is independent
    graph.set_fixed(1)
    assert graph.is_fixed(1) and not graph.is_fixed(0)


def test_factors_round_trip_and_robust_kernels():
    graph = chain_se2(4)
    graph.add_relative_pose(0, 3, [3.0, 0.0, 0.0], np.eye(3))
    count = graph.set_loop_closure_robust_kernels(cairn.RobustKernel("huber", 2.0))
    assert count == 1
    factors = graph.factors()
    assert [f.tag for f in factors] == ["EDGE_SE2"] * 4
    assert factors[3].vertices == [0, 3]
    assert factors[3].robust.type == "huber" and factors[3].robust.width == 2.0
    assert factors[0].robust.type == "none"
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.RobustKernel("nope")
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.RobustKernel("huber", -1.0)


def test_connected_components():
    graph = chain_se2(3)
    graph.add_pose(10, [0, 0, 0])
    graph.add_pose(11, [1, 0, 0])
    graph.add_relative_pose(10, 11, [1, 0, 0], np.eye(3))
    assert graph.connected_components() == [[0, 1, 2], [10, 11]]
