#!/usr/bin/env python3
"""Optimizes a pose graph with cairn and plots it before and after (matplotlib).

    PYTHONPATH=build/python python3 examples/python/optimize_and_plot.py \
        ../shared/datasets/intel.g2o --output intel.png

Without a file it optimizes a simulated Manhattan world. Prints the chi2 before and after and
the 1-sigma position uncertainty of the last pose.
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cairn  # noqa: E402


def load(path):
    if path is None:
        graph, _ = cairn.simulate(cairn.SimulationOptions(world="manhattan", pose_count=500))
        return graph, "simulated Manhattan world"
    return cairn.read_graph(path), path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("graph", nargs="?", help="a .g2o or .graph file (default: simulated)")
    parser.add_argument("--output", default="cairn_plot.png", help="the PNG to write")
    args = parser.parse_args()

    try:
        graph, name = load(args.graph)
    except cairn.Error as error:  # the message names file and line
        sys.exit(f"error: {error}")
    before, chi2_before = graph.poses(), graph.chi2()
    summary = cairn.optimize(graph)
    after, chi2_after = graph.poses(), graph.chi2()
    last = graph.pose_ids()[-1]
    covariance = cairn.marginal_covariances(graph, [last])[last]
    sigma = np.sqrt(np.diag(covariance)[:2])
    print(f"{name}: {graph.num_vertices} vertices, {graph.num_factors} factors")
    print(f"chi2 {chi2_before:.6g} (input) -> {chi2_after:.6g} in {summary.iterations} "
          f"iterations, {summary.total_seconds:.3f} s ({summary.termination})")
    print(f"pose {last}: 1-sigma x {sigma[0]:.4f} m, y {sigma[1]:.4f} m")

    figure, axes = plt.subplots(1, 2, figsize=(11, 5), sharex=True, sharey=True)
    for ax, poses, chi2, title in ((axes[0], before, chi2_before, "input"),
                                   (axes[1], after, chi2_after, "optimized")):
        ax.plot(poses[:, 0], poses[:, 1], linewidth=0.6)
        ax.set_title(f"{title} (chi2 {chi2:.4g})")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
    axes[0].set_ylabel("y [m]")
    figure.suptitle(name)
    figure.tight_layout()
    figure.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
