import numpy as np
import pytest

import cairn


def test_simulation_ground_truth_and_ate(manhattan):
    graph, truth = manhattan
    assert truth.kind == "se2"
    assert truth.ground_truth.shape == (graph.num_vertices, 3)
    assert truth.ids == sorted(graph.vertex_ids())
    assert truth.loop_closures > 0 and truth.odometry_factors == graph.num_vertices - 1
    groundtruth = cairn.ground_truth_graph(truth)
    assert cairn.ate(groundtruth, groundtruth).rmse == pytest.approx(0.0, abs=1e-12)
    before = cairn.ate(graph, groundtruth)
    cairn.optimize(graph)
    after = cairn.ate(graph, groundtruth)
    assert after.rmse < before.rmse
    assert after.errors.shape == (graph.num_vertices,)
    assert after.alignment.rotation.shape == (3, 3)
    rpe = cairn.rpe(graph, groundtruth, delta=5)
    assert rpe.delta == 5 and rpe.translation.count == graph.num_vertices - 5


def test_sim3_alignment_recovers_scale(sphere):
    _, truth = sphere
    poses = truth.ground_truth.copy()
    scaled = poses.copy()
    scaled[:, :3] *= 0.5
    timestamps = np.arange(len(poses), dtype=float)
    estimate = cairn.Trajectory(timestamps, scaled)
    groundtruth = cairn.Trajectory(timestamps, poses)
    result = cairn.ate(estimate, groundtruth, alignment="sim3", association="timestamp")
    assert result.alignment.scale == pytest.approx(2.0, rel=1e-9)
    assert result.rmse == pytest.approx(0.0, abs=1e-9)


def test_tum_round_trip(tmp_path, sphere):
    graph, _ = sphere
    path = tmp_path / "estimate.tum"
    cairn.write_tum(graph, str(path))
    trajectory = cairn.read_trajectory(str(path))
    assert len(trajectory) == graph.num_vertices
    np.testing.assert_allclose(trajectory.poses, cairn.Trajectory.from_graph(graph).poses, atol=1e-15)


def test_bad_trajectories():
    with pytest.raises(ValueError, match=r"\(N, 7\)"):
        cairn.Trajectory([0.0], np.zeros((1, 3)))
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.Trajectory([1.0, 0.0], np.tile([0, 0, 0, 0, 0, 0, 1.0], (2, 1)))  # not increasing
    with pytest.raises(TypeError):
        cairn.ate("a", "b")
    with pytest.raises(cairn.InvalidArgumentError, match="world"):
        cairn.SimulationOptions(world="moon")
