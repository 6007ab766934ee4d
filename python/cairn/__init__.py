"""cairn: a pose-graph SLAM back-end on Ceres Solver.

Build or read a graph, optimize it, ask for its uncertainty and its structure:

    import cairn
    graph = cairn.read_graph("intel.g2o")
    summary = cairn.optimize(graph)
    poses = graph.poses()                       # (N, 3) for SE2, (N, 7) for SE3
    covariances = cairn.marginal_covariances(graph, [10, 20])

Errors are cairn.Error subclasses carrying cairn's messages ("file.g2o:12: EDGE_SE2: ...").
Everything is implemented in C++ (the extension cairn._cairn); this package re-exports it.
"""

from ._cairn import *  # noqa: F401,F403
from ._cairn import __version__  # noqa: F401
