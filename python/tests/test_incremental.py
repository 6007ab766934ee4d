import numpy as np
import pytest

import cairn


def replay(graph, optimizer):
    """Feeds `graph` pose by pose (each with its factors to earlier poses), updating each step."""
    ids = sorted(graph.vertex_ids())
    position = {vertex_id: k for k, vertex_id in enumerate(ids)}
    factors = sorted(graph.factors(), key=lambda f: max(position[v] for v in f.vertices))
    k = 0
    for vertex_id in ids:
        optimizer.add_pose(vertex_id, graph.estimate(vertex_id))
        while k < len(factors) and max(position[v] for v in factors[k].vertices) == position[vertex_id]:
            optimizer.add_factor(factors[k])
            k += 1
        summary = optimizer.update()
        assert summary.converged, summary.termination


def test_replay_reaches_the_batch_optimum(manhattan):
    graph, _ = manhattan
    optimizer = cairn.IncrementalOptimizer()
    replay(graph, optimizer)
    assert optimizer.num_vertices == graph.num_vertices
    assert optimizer.num_factors == graph.num_factors
    batch = graph.copy()
    cairn.optimize(batch)
    assert optimizer.chi2() == pytest.approx(batch.chi2(), rel=1e-6)
    exported = optimizer.export_graph()
    assert exported.chi2() == pytest.approx(optimizer.chi2(), rel=1e-12)
    np.testing.assert_allclose(optimizer.estimate(10), exported.estimate(10))
    assert optimizer.marginal_covariance(10).shape == (3, 3)


def test_remove_factor_and_budget_callback():
    optimizer = cairn.IncrementalOptimizer(options=cairn.IncrementalOptions(relinearize_threshold=1e-4))
    for i in range(4):
        optimizer.add_pose(i, [float(i), 0.0, 0.0])
    for i in range(3):
        optimizer.add_relative_pose(i, i + 1, [1.0, 0.0, 0.0], np.eye(3))
    optimizer.update()
    wrong = optimizer.add_relative_pose(0, 3, [5.0, 2.0, 1.0], np.eye(3))
    seen = []
    summary = optimizer.update(callback=lambda it: seen.append(it.iteration) or False)
    assert summary.termination == "USER_STOP" and seen == [1]
    optimizer.update()
    assert optimizer.chi2() > 1.0
    optimizer.remove_factor(wrong)
    optimizer.update()
    assert optimizer.chi2() == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(cairn.NotFoundError):
        optimizer.remove_factor(wrong)


def test_singular_system_raises_and_recovers():
    optimizer = cairn.IncrementalOptimizer()
    optimizer.add_pose(0, [0.0, 0.0, 0.0])
    optimizer.add_pose(1, [1.0, 0.0, 0.0])
    optimizer.add_relative_pose(0, 1, [1.0, 0.0, 0.0], np.eye(3))
    optimizer.update()
    optimizer.add_pose(2, [2.0, 0.0, 0.0])
    # Pose 2's only factor is far beyond its Tukey width: weight 0, nothing determines pose 2.
    outlier = optimizer.add_factor(cairn.Factor("EDGE_SE2", [1, 2], [100.0, 0.0, 0.0], np.eye(3),
                                                cairn.RobustKernel("tukey", 1.0)))
    with pytest.raises(cairn.FailedPreconditionError, match="positive definite"):
        optimizer.update()
    optimizer.remove_factor(outlier)
    optimizer.add_relative_pose(1, 2, [1.0, 0.0, 0.0], np.eye(3))
    assert optimizer.update().converged


def test_bad_options():
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.IncrementalOptions(relinearize_threshold=-1.0).validate()


def chain_optimizer(count=6):
    optimizer = cairn.IncrementalOptimizer()
    for i in range(count):
        optimizer.add_pose(i, [1.1 * i, 0.2 * i, 0.05 * i])
    for i in range(count - 1):
        optimizer.add_relative_pose(i, i + 1, [1.0, 0.0, 0.0], np.eye(3))
    optimizer.add_relative_pose(0, count - 1, [count - 0.5, 0.3, 0.1], np.eye(3))
    return optimizer


def test_callback_returning_none_goes_on():
    seen = []
    summary = chain_optimizer().update(callback=lambda it: seen.append(it.max_step))
    assert summary.converged and len(seen) == summary.iterations > 1


def test_callback_may_return_numpy_booleans():
    summary = chain_optimizer().update(callback=lambda it: np.float64(it.iteration) < 1.5)
    assert summary.termination == "USER_STOP" and summary.iterations == 2


def test_callback_bad_return_and_exception_are_raised():
    optimizer = chain_optimizer()
    with pytest.raises(TypeError, match="callback must return None, True or False, not str"):
        optimizer.update(callback=lambda it: "go")

    def fail(iteration):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        optimizer.update(callback=fail)
    assert optimizer.update().converged  # the optimizer is still usable


def test_optimizer_outlives_its_registry():
    registry = cairn.Registry()
    optimizer = cairn.IncrementalOptimizer(registry)
    graph = cairn.PoseGraph(registry)
    del registry
    optimizer.add_pose(0, [0.0, 0.0, 0.0])
    graph.add_pose(0, [0.0, 0.0, 0.0])
    assert optimizer.num_vertices == 1 and graph.num_vertices == 1
    optimizer.add_pose(1, [1.0, 0.0, 0.0])
    optimizer.add_relative_pose(0, 1, [1.0, 0.0, 0.0], np.eye(3))
    assert optimizer.update().converged
    assert optimizer.factor_nonzeros > 0


def test_closure_gate_keeps_true_closures_and_rejects_far_ones():
    optimizer = cairn.IncrementalOptimizer()
    information = np.eye(3) / 0.01
    for i in range(3):
        optimizer.add_pose(i, [float(i), 0.0, 0.0])
    optimizer.add_relative_pose(0, 1, [1.0, 0.0, 0.0], information)
    optimizer.add_relative_pose(1, 2, [1.0, 0.0, 0.0], information)
    gate = cairn.OnlineClosureGate(optimizer)
    true_ticket = gate.offer(cairn.Factor("EDGE_SE2", [0, 2], [2.0, 0.0, 0.0], information))
    far_ticket = gate.offer(cairn.Factor("EDGE_SE2", [0, 2], [9.0, 3.0, 0.0], information))
    summary = gate.update()
    assert summary.accepted == 1 and summary.rejected == 1
    true_closure, far_closure = gate.closures[true_ticket], gate.closures[far_ticket]
    assert true_closure.verdict == "accepted" and true_closure.key >= 0
    assert far_closure.verdict == "rejected"
    assert far_closure.distance > 10 * far_closure.threshold
    assert optimizer.num_factors == 3
    # Judged again at the map that holds the true closure: the map knows pose 2 better now.
    distance, leverage = optimizer.gate_distance([far_closure.factor])
    assert distance > far_closure.distance
    assert 0.0 < leverage < far_closure.leverage
    joint = optimizer.joint_marginal_covariance([1, 2])
    assert joint.shape == (6, 6)
    np.testing.assert_allclose(joint[3:, 3:], optimizer.marginal_covariance(2), rtol=1e-9)
    # Every measurement agrees: chi2 0, so the variance of unit weight is 0.
    assert optimizer.variance_of_unit_weight() == pytest.approx(0.0, abs=1e-12)
    assert gate.closure(true_ticket).verdict == "accepted"
    gate.retract(true_ticket)
    assert gate.closure(true_ticket).verdict == "retracted"
    assert optimizer.num_factors == 2
    with pytest.raises(IndexError):
        gate.closure(99)


def test_closure_gate_bad_input():
    optimizer = cairn.IncrementalOptimizer()
    optimizer.add_pose(0, [0.0, 0.0, 0.0])
    gate = cairn.OnlineClosureGate(optimizer)
    with pytest.raises(cairn.InvalidArgumentError):
        gate.offer(cairn.Factor("EDGE_SE2", [0, 5], [1.0, 0.0, 0.0], np.eye(3)))
    assert gate.closures == []
    with pytest.raises(TypeError):
        cairn.OnlineClosureGate(object())
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.ClosureGateOptions(accept_probability=1.5).validate()
    with pytest.raises(cairn.InvalidArgumentError):
        optimizer.joint_marginal_covariance([0, 0])
