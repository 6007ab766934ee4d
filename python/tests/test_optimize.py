import json
import subprocess

import numpy as np
import pytest

import cairn
from conftest import chain_se2, dataset, tool


def optimize_with_tool(path, tmp_path, *flags):
    summary = tmp_path / "summary.json"
    output = tmp_path / "optimized.g2o"
    subprocess.run([str(tool("cairn_optimize")), f"--input={path}", f"--output={output}",
                    f"--summary_json={summary}", *flags], check=True, capture_output=True)
    return json.loads(summary.read_text()), cairn.read_graph(str(output))


def test_optimize_matches_the_command_line_tool(manhattan, tmp_path):
    graph, _ = manhattan
    path = tmp_path / "manhattan.g2o"
    cairn.write_graph(graph, str(path))
    from_tool, tool_graph = optimize_with_tool(path, tmp_path)
    graph = cairn.read_graph(str(path))
    odometry_chi2 = graph.chi2()
    summary = cairn.optimize(graph)
    assert summary.converged and summary.termination == "CONVERGENCE"
    assert summary.final_chi2 == pytest.approx(from_tool["final_chi2"], rel=1e-6)
    assert summary.initial_guess.estimates_chi2 == pytest.approx(odometry_chi2)
    assert summary.final_chi2 < 0.05 * odometry_chi2
    np.testing.assert_allclose(graph.poses(), tool_graph.poses(), atol=1e-6)


def test_optimize_intel_matches_the_tool(tmp_path):
    path = dataset("intel.g2o")
    from_tool, _ = optimize_with_tool(path, tmp_path)
    graph = cairn.read_graph(str(path))
    summary = cairn.optimize(graph)
    assert summary.final_chi2 == pytest.approx(from_tool["final_chi2"], rel=1e-6)
    assert graph.chi2() == pytest.approx(summary.final_chi2, rel=1e-9)


def test_summary_fields():
    graph = chain_se2(5)
    graph.add_relative_pose(0, 4, [4.2, 0.0, 0.0], np.eye(3))
    summary = cairn.optimize(graph, cairn.OptimizerOptions(initial_guess="estimates"))
    assert summary.vertices == 5 and summary.factors == 5 and summary.components == 1
    assert summary.initial_chi2 == pytest.approx(0.04)
    assert 0 < summary.final_chi2 < summary.initial_chi2
    assert summary.constant_vertices == [0]
    assert summary.initial_guess.used == "estimates"
    assert summary.minimizer in ("cairn", "ceres") and summary.ordering in ("amd", "metis", "ceres")
    assert len(summary.trace) == summary.iterations + 1
    assert summary.trace[-1].chi2 == pytest.approx(summary.final_objective)
    assert summary.final_objective == pytest.approx(summary.final_chi2)


def test_options_keywords_and_names():
    options = cairn.OptimizerOptions(max_iterations=7, algorithm="dogleg", ordering="metis")
    assert options.max_iterations == 7
    assert options.algorithm == "dogleg" and options.ordering == "metis"
    assert options.initial_guess == "auto" and options.sparse_library == "suitesparse"
    with pytest.raises(cairn.InvalidArgumentError, match="algorithm"):
        options.algorithm = "newton"
    with pytest.raises(TypeError, match="max_iteration"):
        cairn.OptimizerOptions(max_iteration=3)
    with pytest.raises(TypeError, match="validate"):
        cairn.OptimizerOptions(validate=1)  # a method, not an option
    options.max_iterations = -1
    with pytest.raises(cairn.InvalidArgumentError):
        options.validate()
    graph = chain_se2(3)
    before = graph.poses()
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.optimize(graph, options)
    np.testing.assert_array_equal(graph.poses(), before)


def test_iteration_limit_reports_no_convergence(sphere):
    graph, _ = sphere
    summary = cairn.optimize(graph, cairn.OptimizerOptions(max_iterations=1, initial_guess="estimates"))
    assert summary.iterations == 1
    assert summary.termination == "NO_CONVERGENCE" and not summary.converged


def test_gnc_rejects_planted_outliers(manhattan):
    graph, truth = manhattan
    outliers = cairn.plant_outlier_loop_closures(graph, 10, seed=4)
    summary = cairn.optimize_gnc(graph, cairn.GncOptions(loss="tls"))
    assert set(outliers) <= set(summary.rejected)
    assert len(summary.weights) == graph.num_factors


def test_consistent_optimization_rejects_planted_outliers(manhattan):
    graph, truth = manhattan
    outliers = cairn.plant_outlier_loop_closures(graph, 10, seed=4)
    summary = cairn.optimize_consistent(
        graph, cairn.ConsistentOptimizationOptions(admit_probability=0.9999))
    assert set(outliers) <= set(summary.rejected)
    assert summary.consistency.pairs > 0
    assert summary.converged and summary.kept_chi2 <= summary.final_chi2
    with pytest.raises(cairn.InvalidArgumentError):
        cairn.optimize_consistent(graph, cairn.ConsistentOptimizationOptions(max_rounds=-1))


def test_pairwise_only_keeps_the_supported_closures(manhattan):
    graph, truth = manhattan
    cairn.plant_outlier_loop_closures(graph, 10, seed=4)
    summary = cairn.optimize_consistent(
        graph, cairn.ConsistentOptimizationOptions(pairwise_only=True))
    assert summary.kept == summary.consistency.supported
    assert summary.rounds == 0 and summary.converged


def test_cycle_space_reaches_the_vertex_space_optimum(manhattan):
    graph, _ = manhattan
    vertex_space = graph.copy()
    cairn.optimize(vertex_space)
    summary = cairn.optimize_cycle_space(graph, cairn.CycleSolverOptions(method="lagrange"))
    assert summary.loops > 0
    assert summary.final_chi2 == pytest.approx(vertex_space.chi2(), rel=1e-6)


def test_cycle_space_path_equation_is_held():
    graph = chain_se2(4)
    graph.add_relative_pose(0, 3, [3.3, 0.0, 0.0], np.eye(3))
    equation = cairn.PathEquation(0, 2, [2.5, 0.0, 0.0])
    assert equation.from_id == 0 and equation.to_id == 2
    summary = cairn.optimize_cycle_space(graph, cairn.CycleSolverOptions(path_equations=[equation]))
    assert summary.path_equations == 1
    np.testing.assert_allclose(graph.estimate(2) - graph.estimate(0), [2.5, 0.0, 0.0], atol=1e-8)


def test_apply_initial_guess():
    graph = chain_se2(4)
    graph.set_estimate(3, [10.0, 5.0, 1.0])
    report = cairn.apply_initial_guess(graph, "spanning_tree")
    assert report.used == "spanning_tree"
    np.testing.assert_allclose(graph.estimate(3), [3.0, 0.0, 0.0], atol=1e-12)
