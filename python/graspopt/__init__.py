"""graspopt: the grasp that needs the least joint torque to both resist every
required wrench and give every required acceleration, over a workspace of poses
(Watanabe & Yoshikawa 2003).

The compiled core (``graspopt._core``) holds the mechanics, the vertex LP, the
search and the scenario file reader; this package re-exports it and adds what
is easier in Python: scenario file entry points (``load``, ``loads``, ``build``,
``dump``, ``ScenarioError``), result.json, figures and the ``graspopt`` command line.
"""

from ._core import *  # noqa: F401,F403
from ._core import __version__, diagnose, evaluate, solve  # noqa: F401
from .scenario_file import ScenarioError, build, dump, load, load_file, loads  # noqa: F401
from . import paper  # noqa: E402,F401  (graspopt.paper.case1() after a plain import graspopt)


def solve_refined(scenario, *, algorithm: str = "slsqp", base_box: float = -1.0, max_evaluations: int = 200,
                  **solve_options):
    """Solve on the grid (``solve(scenario, **solve_options)``), then refine its optimum continuously.

    Returns ``(result, refined)``: the SearchResult and the RefineResult (whose ``rho`` is always a
    verified value; when ``refined.refined`` is false the grid optimum stands and ``refined.reason`` says
    why). An infeasible or interrupted search gives ``refined = None``.
    """
    result = solve(scenario, **solve_options)
    if result.status != "optimal":
        return result, None
    return result, refine(scenario, result, algorithm=algorithm, base_box=base_box, max_evaluations=max_evaluations)
