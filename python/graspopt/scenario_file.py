"""Scenario files: a TOML description of everything a :class:`Scenario` holds.

``load(path)`` reads a file and returns the validated ``Scenario``;
``loads(text)`` does the same for a string; ``build(description)`` builds a
scenario from the same structure as a plain Python ``dict`` (what
``tomllib`` returns for the file); ``dump(description)`` writes such a dict as
TOML, so that ``loads(dump(d))`` gives the same scenario as ``build(d)``.

The reader is the C++ core's (``graspopt::load_scenario``, toml++): every
field is checked there before anything is built, and a problem raises
:class:`ScenarioError` (a ``ValueError``) whose message names the file, the
field as a dotted path (``hand.fingers[0].links[1].mass``) and what was
expected. A description dict becomes a TOML table at the binding (numpy arrays
count as lists). ``hand.urdf = "package://PKG/..."`` is looked up in
GRASPOPT_PACKAGE_PATH, to which these entry points append the installed
example-robot-data's robots folder. The format is described field by field in
``docs/scenario-format.md``.
"""

from __future__ import annotations

import functools
import importlib.metadata
import json
import math
import os
import re
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from . import _core

__all__ = ["ScenarioError", "LoadedScenario", "load", "loads", "load_file", "as_loaded", "build", "dump", "FORMAT"]

FORMAT = "graspopt-scenario/1"


class ScenarioError(ValueError):
    """A scenario file (or description) that cannot be used: names the file, the field and what was expected.

    Raised for the core's graspopt::ScenarioError (the binding builds it from its source, field and detail)."""

    def __init__(self, source: str, field: str, message: str):
        self.source = source
        self.field = field
        self.detail = message
        super().__init__(f"{source}: {field}: {message}" if field else f"{source}: {message}")


@dataclass
class LoadedScenario:
    """A scenario with what the file says beyond it: solver options and drawing hints."""

    scenario: Any
    solver: dict = field(default_factory=dict)
    description: dict = field(default_factory=dict)
    source: str = "<description>"
    pivot: Optional[np.ndarray] = None  # the workspace's centre of rotation, when generated so
    translation_grid: bool = False      # the workspace is a translation grid
    # where the object frame Σ_O (every output's) has its origin in the frame the file gives the object in
    # (a solid is moved to its centre of mass); zero when they coincide
    object_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))


# ----------------------------------------------------------------------------------------------- package://
PACKAGE_PATH = "GRASPOPT_PACKAGE_PATH"


@functools.lru_cache(maxsize=1)
def _example_robot_data() -> Optional[str]:
    """The robots folder of the installed example-robot-data distribution
    (.../cmeel.prefix/share/example-robot-data/robots; it ships data and no module), or None."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return None
    marker = "share/example-robot-data/robots/"
    for f in dist.files or []:
        name = str(f).replace(os.sep, "/")
        if marker in name:
            return str(dist.locate_file(name[:name.index(marker) + len(marker) - 1]))
    return None


def _package_path():
    """Make example-robot-data's robots findable by ``hand.urdf = "package://PKG/..."``: its folder is
    appended to GRASPOPT_PACKAGE_PATH (the core's reader searches it, then ROS_PACKAGE_PATH)."""
    robots = _example_robot_data()
    if robots is None:
        return
    dirs = [d for d in os.environ.get(PACKAGE_PATH, "").split(":") if d]
    if robots not in dirs:
        os.environ[PACKAGE_PATH] = ":".join(dirs + [robots])


def _loaded(d: dict) -> LoadedScenario:
    return LoadedScenario(d["scenario"], d["solver"], d["description"], d["source"],
                          None if d["pivot"] is None else np.asarray(d["pivot"], dtype=float), d["translation_grid"],
                          np.asarray(d["object_offset"], dtype=float))


# ----------------------------------------------------------------------------------------------- entry points
def build_loaded(description: dict, source: str = "<description>", default_name: str = "scenario",
                 base_dir=None) -> LoadedScenario:
    """Check a description (the TOML structure as a dict) and build its scenario, with the file's extras.
    Relative file names in it (``hand.urdf``) start at ``base_dir`` (default: the current directory)."""
    _package_path()
    return _loaded(_core._build_scenario(description, source, default_name, _dir(base_dir)))


def build(description: dict, source: str = "<description>", base_dir=None) -> _core.Scenario:
    """The scenario of a description (a dict shaped like the TOML file)."""
    return build_loaded(description, source, base_dir=base_dir).scenario


def load_file(path) -> LoadedScenario:
    """A scenario file, with its solver options and drawing hints."""
    _package_path()
    return _loaded(_core._load_scenario_file(os.fspath(path)))


def load(path) -> _core.Scenario:
    """The validated Scenario of a TOML scenario file; raises ScenarioError naming the file and field."""
    return load_file(path).scenario


def as_loaded(scenario) -> LoadedScenario:
    """load_file's LoadedScenario as it is, or a Scenario (load's, loads', build's, graspopt.paper's) without the
    file's drawing hints: what the figures take, so that either loader's result can be drawn."""
    if isinstance(scenario, LoadedScenario):
        return scenario
    if isinstance(scenario, _core.Scenario):
        return LoadedScenario(scenario, source=scenario.name)
    raise TypeError(f"expected a Scenario (graspopt.load) or a LoadedScenario (graspopt.load_file), "
                    f"got {type(scenario).__name__}")


def loads(text: str, source: str = "<string>", base_dir=None) -> _core.Scenario:
    """The validated Scenario of TOML text; relative file names (``hand.urdf``) start at ``base_dir``
    (default: the current directory)."""
    _package_path()
    return _loaded(_core._parse_scenario(text, source, base_dir=_dir(base_dir))).scenario


def _dir(base_dir) -> str:
    return "" if base_dir is None else os.fspath(base_dir)


# ----------------------------------------------------------------------------------------------- writing
_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k: str) -> str:
    if not isinstance(k, str):
        raise TypeError(f"TOML keys must be strings, got {k!r}")
    return k if _BARE_KEY.match(k) else json.dumps(k)


def _plain(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, tuple):
        return list(v)
    return v


def _scalar(v: Any) -> str:
    v = _plain(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(_scalar(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_scalar(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def _is_table_array(v: Any) -> bool:
    v = _plain(v)
    return isinstance(v, list) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _emit(lines: list, table: dict, path: str):
    simple = [(k, v) for k, v in table.items() if not isinstance(_plain(v), dict) and not _is_table_array(v)]
    nested = [(k, v) for k, v in table.items() if isinstance(_plain(v), dict) or _is_table_array(v)]
    for k, v in simple:
        lines.append(f"{_key(k)} = {_scalar(v)}")
    for k, v in nested:
        sub = f"{path}.{_key(k)}" if path else _key(k)
        if isinstance(_plain(v), dict):
            lines.append("")
            lines.append(f"[{sub}]")
            _emit(lines, v, sub)
        else:
            for item in _plain(v):
                lines.append("")
                lines.append(f"[[{sub}]]")
                _emit(lines, item, sub)


def dump(description: dict) -> str:
    """A description (dict shaped like the file) as TOML text; ``loads(dump(d))`` equals ``build(d)``."""
    if not isinstance(description, dict):
        raise TypeError("dump expects a description dict")
    lines: list[str] = []
    _emit(lines, description, "")
    return "\n".join(lines).lstrip("\n") + "\n"
