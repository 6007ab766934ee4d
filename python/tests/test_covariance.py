import numpy as np
import pytest

import cairn
from conftest import chain_se2


def test_two_pose_covariance_is_the_inverse_information():
    information = np.diag([4.0, 9.0, 16.0])
    graph = chain_se2(2, information)
    covariances = cairn.marginal_covariances(graph, [0, 1])
    assert set(covariances) == {0, 1}
    np.testing.assert_array_equal(covariances[0], np.zeros((3, 3)))  # the gauge
    np.testing.assert_allclose(covariances[1], np.diag([0.25, 1 / 9, 1 / 16]), atol=1e-12)


def test_se3_block_shapes_and_symmetry(sphere):
    graph, _ = sphere
    cairn.optimize(graph)
    covariances = cairn.marginal_covariances(graph, [3, 50])
    for block in covariances.values():
        assert block.shape == (6, 6)
        np.testing.assert_allclose(block, block.T, atol=1e-12)
        assert np.all(np.linalg.eigvalsh(block) > 0)
    joint = cairn.joint_covariances(graph, [(3, 50)])
    block = joint[(3, 50)]
    assert block.shape == (12, 12)
    np.testing.assert_allclose(block[:6, :6], covariances[3], rtol=1e-9, atol=1e-14)
    np.testing.assert_allclose(block[6:, 6:], covariances[50], rtol=1e-9, atol=1e-14)


def test_every_pose_by_default_and_unknown_ids_raise():
    graph = chain_se2(4)
    assert sorted(cairn.marginal_covariances(graph)) == [0, 1, 2, 3]
    with pytest.raises(cairn.Error, match="17"):
        cairn.marginal_covariances(graph, [17])


def test_one_factorization_for_marginals_and_pairs_and_gating():
    information = np.diag([4.0, 9.0, 16.0])
    graph = chain_se2(3, information)
    marginals, joint, report = cairn.covariances(graph, [1, 2], [(1, 2)])
    np.testing.assert_allclose(marginals[1], cairn.marginal_covariances(graph, [1])[1])
    assert joint[(1, 2)].shape == (6, 6)
    assert report.ordering in ("amd", "metis") and report.factor_entries > 0
    # One standard deviation along x of pose 1: squared distance 1.
    distance = cairn.mahalanobis_squared(marginals[1], [0.5, 0.0, 0.0])
    assert distance == pytest.approx(1.0)
    with pytest.raises(ValueError, match="3x3"):
        cairn.mahalanobis_squared(np.eye(4), np.zeros(4))
