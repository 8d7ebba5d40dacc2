"""graspopt: the grasp that needs the least joint torque to both resist every
required wrench and give every required acceleration, over a workspace of poses
(Watanabe & Yoshikawa 2003).

The compiled core (``graspopt._core``) holds the mechanics, the vertex LP and the
search; this package re-exports it and adds what is easier in Python.
"""

from ._core import *  # noqa: F401,F403
from ._core import __version__  # noqa: F401
