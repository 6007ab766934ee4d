"""Shared fixtures of the Python tests. CTest sets PYTHONPATH to build/python and the
CAIRN_* variables below (python/CMakeLists.txt)."""

import os
import pathlib

import numpy as np
import pytest

import cairn

SOURCE_DIR = pathlib.Path(os.environ.get("CAIRN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY_DIR = pathlib.Path(os.environ.get("CAIRN_BINARY_DIR", SOURCE_DIR / "build"))
DATA_DIR = pathlib.Path(os.environ.get("CAIRN_DATA_DIR", SOURCE_DIR.parent / "shared" / "datasets"))


def dataset(name):
    """The public dataset `name` (see docs), or skip the test when it is not on this machine."""
    path = DATA_DIR / name
    if not path.is_file():
        pytest.skip(f"{path} not found")
    return path


def tool(name):
    path = BINARY_DIR / "examples" / name
    if not path.is_file():
        pytest.skip(f"{path} not built")
    return path


@pytest.fixture
def manhattan():
    """A small simulated planar graph with its ground truth (estimates: noisy odometry)."""
    options = cairn.SimulationOptions(world="manhattan", pose_count=200, seed=3)
    return cairn.simulate(options)


@pytest.fixture
def sphere():
    options = cairn.SimulationOptions(world="sphere", pose_count=100, seed=5)
    return cairn.simulate(options)


def chain_se2(count=4, information=None):
    """Poses 0..count-1 one metre apart on the x axis, with odometry edges between them."""
    graph = cairn.PoseGraph()
    information = np.eye(3) if information is None else information
    for i in range(count):
        graph.add_pose(i, [float(i), 0.0, 0.0])
    for i in range(count - 1):
        graph.add_relative_pose(i, i + 1, [1.0, 0.0, 0.0], information)
    return graph
