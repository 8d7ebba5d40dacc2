"""graspopt: the grasp that needs the least joint torque to both resist every
required wrench and give every required acceleration, over a workspace of poses
(Watanabe & Yoshikawa 2003).

The compiled core (``graspopt._core``) holds the mechanics, the vertex LP, the
search and the scenario file reader; this package re-exports it and adds what
is easier in Python: scenario file entry points (``load``, ``loads``, ``build``,
``dump``, ``ScenarioError``), result.json, figures and the ``graspopt`` command line.
"""

import sys as _sys


def _ctrl_c_in(e: BaseException) -> bool:
    """The exception is Ctrl-C, or an import error it caused (numpy's import turns it into one)."""
    while e is not None:
        if isinstance(e, KeyboardInterrupt):
            return True
        e = e.__cause__ or e.__context__
    return False


try:
    from ._core import *  # noqa: F401,F403
    from ._core import __version__, diagnose, evaluate, solve  # noqa: F401
    from .scenario_file import ScenarioError, build, dump, load, load_file, loads  # noqa: F401
    from . import paper  # noqa: E402,F401  (graspopt.paper.case1() after a plain import graspopt)
except BaseException as _e:
    # The command line (`graspopt`, or `python -m graspopt`: argv[0] is "-m" while the package loads)
    # exits 130 on Ctrl-C, as during a command, with no traceback; an importing program gets the exception.
    if _ctrl_c_in(_e) and (_sys.argv[:1] == ["-m"] or _sys.argv[0].rsplit("/", 1)[-1] == "graspopt"):
        _sys.stderr.write("graspopt: interrupted\n")
        raise SystemExit(130) from None
    raise


def solve_refined(scenario, *, algorithm: str = "slsqp", base_box: float = -1.0, rotation_box: float = 0.0,
                  max_evaluations: int = 200, **solve_options):
    """Solve on the grid (``solve(scenario, **solve_options)``), then refine its optimum continuously.

    Returns ``(result, refined)``: the SearchResult and the RefineResult (whose ``rho`` is always a
    verified value; when ``refined.refined`` is false the grid optimum stands and ``refined.reason`` says
    why). An infeasible or interrupted search gives ``refined = None``.
    """
    result = solve(scenario, **solve_options)
    if result.status != "optimal":
        return result, None
    return result, refine(scenario, result, algorithm=algorithm, base_box=base_box, rotation_box=rotation_box,
                          max_evaluations=max_evaluations)
