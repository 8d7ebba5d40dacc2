"""Scenario files: a TOML description of everything a :class:`Scenario` holds.

``load(path)`` reads a file and returns the validated ``Scenario``;
``loads(text)`` does the same for a string; ``build(description)`` builds a
scenario from the same structure as a plain Python ``dict`` (what
``tomllib`` returns for the file); ``dump(description)`` writes such a dict as
TOML, so that ``loads(dump(d))`` gives the same scenario as ``build(d)``.

Every field is checked before anything is built. A problem raises
:class:`ScenarioError` (a ``ValueError``) whose message names the file, the
field as a dotted path (``hand.fingers[0].links[1].mass``) and what was
expected. The format is described field by field in ``docs/scenario-format.md``.
"""

from __future__ import annotations

import ast
import json
import math
import operator
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import numpy as np

from . import _core

try:  # Python >= 3.11
    import tomllib as _toml
except ModuleNotFoundError:  # pragma: no cover - older Pythons
    import tomli as _toml  # type: ignore[no-redef]

__all__ = ["ScenarioError", "LoadedScenario", "load", "loads", "load_file", "build", "dump", "FORMAT"]

FORMAT = "graspopt-scenario/1"
DEFAULT_G = 9.8
ROUND_DECIMALS = 12  # generated grid coordinates are rounded to this many decimals


class ScenarioError(ValueError):
    """A scenario file (or description) that cannot be used: names the file, the field and what was expected."""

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


# ----------------------------------------------------------------------------------------------- reading helpers
_MISSING = object()

_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}
_EXPR_CHARS = re.compile(r"^[0-9eE+\-*/(). pi]*$")


def _eval_expression(text: str) -> float:
    """A number written as arithmetic over ``pi`` ("pi/2", "-3*pi/4", "0.5"): + - * / and parentheses."""
    if not _EXPR_CHARS.match(text):
        raise ValueError(text)

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and type(node.value) in (int, float):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id == "pi":
            return math.pi
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            v = ev(node.operand)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            return _BINOPS[type(node.op)](ev(node.left), ev(node.right))
        raise ValueError(text)

    return ev(ast.parse(text.strip(), mode="eval"))


def _describe(value: Any) -> str:
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, (int, float)):
        return f"the number {value!r}"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, (list, tuple)):
        return f"an array of {len(value)}"
    return type(value).__name__


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


class _Reader:
    def __init__(self, source: str):
        self.source = source

    def fail(self, path: str, message: str):
        raise ScenarioError(self.source, path, message)

    # scalars ---------------------------------------------------------------------------------------------------
    def number(self, value: Any, path: str, *, positive: bool = False, non_negative: bool = False) -> float:
        expected = "a positive number" if positive else "a non-negative number" if non_negative else "a number"
        if isinstance(value, str):
            try:
                x = _eval_expression(value)
            except (ValueError, SyntaxError, ZeroDivisionError, RecursionError):
                self.fail(path, f"expected {expected} (or an expression over pi such as \"pi/2\"), got {_describe(value)}")
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(path, f"expected {expected}, got {_describe(value)}")
        else:
            x = float(value)
        if not math.isfinite(x):
            self.fail(path, f"expected a finite number, got {x!r}")
        if positive and not x > 0:
            self.fail(path, f"expected a positive number, got {x!r}")
        if non_negative and x < 0:
            self.fail(path, f"expected a non-negative number, got {x!r}")
        return x

    def integer(self, value: Any, path: str, *, minimum: Optional[int] = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(path, f"expected an integer, got {_describe(value)}")
        if minimum is not None and value < minimum:
            self.fail(path, f"expected an integer >= {minimum}, got {value}")
        return int(value)

    def string(self, value: Any, path: str, choices: Optional[tuple] = None) -> str:
        if not isinstance(value, str):
            self.fail(path, f"expected a string, got {_describe(value)}")
        if choices is not None and value not in choices:
            self.fail(path, "expected one of " + ", ".join(repr(c) for c in choices) + f", got {value!r}")
        return value

    def boolean(self, value: Any, path: str) -> bool:
        if not isinstance(value, bool):
            self.fail(path, f"expected true or false, got {_describe(value)}")
        return value

    # arrays ----------------------------------------------------------------------------------------------------
    def array(self, value: Any, path: str, *, what: str = "an array", min_len: int = 0) -> list:
        if not isinstance(value, (list, tuple)):
            self.fail(path, f"expected {what}, got {_describe(value)}")
        if len(value) < min_len:
            if len(value) == 0:
                self.fail(path, f"expected {what} with at least {min_len} entr{'y' if min_len == 1 else 'ies'}, got an empty array")
            self.fail(path, f"expected {what} with at least {min_len} entries, got {len(value)}")
        return list(value)

    def vector(self, value: Any, path: str, dim: int, **kw) -> np.ndarray:
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if not isinstance(value, (list, tuple)) or len(value) != dim:
            got = f"{len(value)} numbers" if isinstance(value, (list, tuple)) else _describe(value)
            self.fail(path, f"expected a vector of {dim} numbers, got {got}")
        return np.array([self.number(v, f"{path}[{i}]", **kw) for i, v in enumerate(value)], dtype=float)

    def matrix(self, value: Any, path: str, rows: int, cols: int) -> np.ndarray:
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if not isinstance(value, (list, tuple)) or len(value) != rows:
            self.fail(path, f"expected a {rows}x{cols} matrix (an array of {rows} rows), got {_describe(value)}")
        return np.array([self.vector(r, f"{path}[{i}]", cols) for i, r in enumerate(value)], dtype=float)

    def values(self, value: Any, path: str) -> list[float]:
        """A list of numbers, or a range table {min, max, step} (max included)."""
        if isinstance(value, dict):
            t = _Table(self, value, path)
            lo = t.number("min")
            hi = t.number("max")
            step = t.number("step", positive=True)
            t.finish()
            if hi < lo:
                self.fail(_join(path, "max"), f"expected max >= min ({lo!r}), got {hi!r}")
            n = int(round((hi - lo) / step))
            if abs(lo + n * step - hi) > 1e-9 * max(1.0, abs(hi), abs(lo)):
                self.fail(_join(path, "step"), f"expected (max - min) to be a whole number of steps, got ({hi!r} - {lo!r}) / {step!r}")
            if n + 1 > 10_000_000:
                self.fail(path, f"expected at most 10,000,000 values, got {n + 1}")
            return [round(lo + i * step, ROUND_DECIMALS) for i in range(n + 1)]
        items = self.array(value, path, what="an array of numbers or a range table {min, max, step}", min_len=1)
        return [self.number(v, f"{path}[{i}]") for i, v in enumerate(items)]


class _Table:
    """One TOML table being read: remembers the keys used, to reject unknown ones."""

    def __init__(self, reader: _Reader, value: Any, path: str):
        if not isinstance(value, dict):
            reader.fail(path, f"expected a table, got {_describe(value)}")
        self.r = reader
        self.d = value
        self.path = path
        self.used: set[str] = set()

    def at(self, key: str) -> str:
        return _join(self.path, key)

    def has(self, key: str) -> bool:
        return key in self.d

    def raw(self, key: str, default: Any = _MISSING, expected: str = "a value") -> Any:
        self.used.add(key)
        if key not in self.d:
            if default is _MISSING:
                self.r.fail(self.at(key), f"missing field (expected {expected})")
            return default
        return self.d[key]

    def number(self, key: str, default: Any = _MISSING, **kw) -> float:
        v = self.raw(key, _MISSING if default is _MISSING else None, "a number")
        if v is None and default is not _MISSING:
            return default
        return self.r.number(v, self.at(key), **kw)

    def integer(self, key: str, default: Any = _MISSING, **kw) -> int:
        v = self.raw(key, _MISSING if default is _MISSING else None, "an integer")
        if v is None and default is not _MISSING:
            return default
        return self.r.integer(v, self.at(key), **kw)

    def string(self, key: str, default: Any = _MISSING, choices: Optional[tuple] = None) -> str:
        v = self.raw(key, _MISSING if default is _MISSING else None, "a string")
        if v is None and default is not _MISSING:
            return default
        return self.r.string(v, self.at(key), choices)

    def boolean(self, key: str, default: Any = _MISSING) -> bool:
        v = self.raw(key, _MISSING if default is _MISSING else None, "true or false")
        if v is None and default is not _MISSING:
            return default
        return self.r.boolean(v, self.at(key))

    def vector(self, key: str, dim: int, default: Any = _MISSING, **kw) -> np.ndarray:
        v = self.raw(key, _MISSING if default is _MISSING else None, f"a vector of {dim} numbers")
        if v is None and default is not _MISSING:
            return default
        return self.r.vector(v, self.at(key), dim, **kw)

    def table(self, key: str, required: bool = True) -> Optional["_Table"]:
        v = self.raw(key, _MISSING if required else None, "a table")
        if v is None:
            return None
        return _Table(self.r, v, self.at(key))

    def tables(self, key: str, min_len: int = 1, what: str = "an array of tables") -> list["_Table"]:
        v = self.raw(key, expected=what)
        items = self.r.array(v, self.at(key), what=what, min_len=min_len)
        return [_Table(self.r, t, f"{self.at(key)}[{i}]") for i, t in enumerate(items)]

    def exactly_one(self, *keys: str) -> str:
        present = [k for k in keys if k in self.d]
        names = ", ".join(f"'{k}'" for k in keys)
        if not present:
            self.r.fail(self.path or "(top level)", f"missing field: expected exactly one of {names}")
        if len(present) > 1:
            self.r.fail(self.at(present[1]), f"conflicts with '{present[0]}': expected exactly one of {names}")
        return present[0]

    def forbid(self, key: str, because: str):
        if key in self.d:
            self.r.fail(self.at(key), f"not allowed here: {because}")

    def finish(self):
        unknown = [k for k in self.d if k not in self.used]
        if unknown:
            allowed = sorted(self.used)
            self.r.fail(self.at(unknown[0]), "unknown field" + (f" (expected one of: {', '.join(allowed)})" if allowed else ""))


# ----------------------------------------------------------------------------------------------- poses
def _pose(r: _Reader, value: Any, path: str) -> np.ndarray:
    """A planar pose [x, y, theta] or a 4x4 homogeneous matrix."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)) and len(value) == 4 and all(isinstance(row, (list, tuple)) for row in value):
        m = r.matrix(value, path, 4, 4)
        if np.abs(m[3] - np.array([0.0, 0.0, 0.0, 1.0])).max() > 1e-12:
            r.fail(f"{path}[3]", "expected the last row of a homogeneous matrix to be [0, 0, 0, 1]")
        rot = m[:3, :3]
        if np.abs(np.einsum("ki,kj->ij", rot, rot) - np.eye(3)).max() > 1e-9 or np.linalg.det(rot) < 0:
            r.fail(path, "expected a rotation (orthonormal, det +1) in the 4x4 matrix's top-left 3x3 block")
        if abs(m[2, 3]) > 1e-12 or np.abs(rot[:, 2] - np.array([0.0, 0.0, 1.0])).max() > 1e-12:
            r.fail(path, "expected a planar pose: no translation along z and z axis unchanged")
        return m
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        r.fail(path, f"expected a planar pose [x, y, theta] or a 4x4 matrix, got {_describe(value)}")
    x, y, th = r.vector(value, path, 3)
    return np.asarray(_core.planar_pose(x, y, th), dtype=float)


def _rotation_about(point: np.ndarray, theta: float) -> np.ndarray:
    return np.asarray(_core.planar_rotation_about(point, theta), dtype=float)


# ----------------------------------------------------------------------------------------------- sections
def _link(r: _Reader, t: _Table) -> _core.Link:
    key = t.exactly_one("length", "tip")
    if key == "length":
        length = t.number("length", positive=True)
        tip = np.array([length, 0.0, 0.0])
    else:
        tip2 = t.vector("tip", 2)
        length = float(np.hypot(tip2[0], tip2[1]))
        if not length > 0:
            r.fail(t.at("tip"), "expected a non-zero vector (the link's length must be positive)")
        tip = np.array([tip2[0], tip2[1], 0.0])
    mass = t.number("mass", positive=True)
    com2 = t.vector("com", 2, default=None)
    com = tip / 2.0 if com2 is None else np.array([com2[0], com2[1], 0.0])
    inertia_raw = t.raw("inertia", "rod")
    if isinstance(inertia_raw, str) and inertia_raw == "rod":
        if key == "length" and com2 is None:
            i = mass * length * length / 12.0
            inertia = np.diag([0.0, i, i])
        else:
            # a thin rod along its tip direction, about its centre of mass
            i = mass * length * length / 12.0
            u = tip / length
            inertia = i * (np.eye(3) - np.outer(u, u))
    elif isinstance(inertia_raw, (list, tuple)):
        inertia = r.matrix(inertia_raw, t.at("inertia"), 3, 3)
        if np.abs(inertia - inertia.T).max() > 1e-12 * (1 + np.abs(inertia).max()):
            r.fail(t.at("inertia"), "expected a symmetric 3x3 matrix")
        if np.linalg.eigvalsh(inertia).min() < -1e-15:
            r.fail(t.at("inertia"), "expected a positive semi-definite 3x3 matrix")
    else:
        if isinstance(inertia_raw, str):
            try:
                _eval_expression(inertia_raw)
            except (ValueError, SyntaxError, ZeroDivisionError):
                r.fail(t.at("inertia"), f"expected \"rod\", a non-negative number (kg m², about the z axis through the "
                                        f"centre of mass) or a 3x3 matrix, got {_describe(inertia_raw)}")
        izz = r.number(inertia_raw, t.at("inertia"), non_negative=True)
        inertia = np.diag([0.0, 0.0, izz])
    lower = t.number("lower")
    upper = t.number("upper")
    if lower > upper:
        r.fail(t.at("lower"), f"expected lower <= upper, got lower {lower!r} > upper {upper!r} (inverted joint limits)")
    radius = t.number("radius", 0.0, non_negative=True)
    t.finish()
    return _core.Link(tip, mass, com, inertia, lower, upper, np.array([0.0, 0.0, 1.0]), radius)


def _hand(r: _Reader, t: _Table) -> _core.Hand:
    fingers_t = t.tables("fingers", what="an array of finger tables ([[hand.fingers]])")
    base = t.table("base", required=False)
    mounts: list[Optional[np.ndarray]] = [None] * len(fingers_t)
    segments = []
    if base is not None:
        t.forbid("base_segments", "'hand.base' generates the base segment")
        spacing = base.number("spacing", positive=True)
        base.finish()
        if len(fingers_t) < 2:
            r.fail(base.at("spacing"), "expected at least 2 fingers for a base of joints 'spacing' apart")
        n = len(fingers_t)
        xs = [(i - (n - 1) / 2) * spacing for i in range(n)]
        for i, x in enumerate(xs):
            mounts[i] = np.asarray(_core.planar_pose(x, 0.0, 0.0), dtype=float)
        segments.append((np.array([xs[0], 0.0]), np.array([xs[-1], 0.0])))
    else:
        raw = t.raw("base_segments", [])
        for i, seg in enumerate(r.array(raw, t.at("base_segments"), what="an array of segments [[x0, y0], [x1, y1]]")):
            p = f"{t.at('base_segments')}[{i}]"
            if not isinstance(seg, (list, tuple)) or len(seg) != 2:
                r.fail(p, f"expected a segment [[x0, y0], [x1, y1]], got {_describe(seg)}")
            segments.append((r.vector(seg[0], f"{p}[0]", 2), r.vector(seg[1], f"{p}[1]", 2)))
    fingers = []
    for i, ft in enumerate(fingers_t):
        name = ft.string("name", f"finger {i + 1}")
        if base is not None:
            ft.forbid("mount", "'hand.base' places the fingers' first joints")
            mount = mounts[i]
        else:
            mount = _pose(r, ft.raw("mount"), ft.at("mount")) if ft.has("mount") else np.eye(4)
        links = [_link(r, lt) for lt in ft.tables("links", what="an array of link tables ([[hand.fingers.links]])")]
        ft.finish()
        try:
            fingers.append(_core.Finger(links, mount, name))
        except ValueError as e:
            _rethrow(r, e, ft.path)
    t.finish()
    return _core.Hand(fingers, segments)


def _candidates(r: _Reader, t: _Table, shape: str, width: float, height: float, vertices: np.ndarray) -> list:
    raw = t.raw("candidates", expected="an array of {point, normal} tables or a generator table")
    path = t.at("candidates")
    out = []
    if isinstance(raw, dict):
        g = _Table(r, raw, path)
        if g.has("per_edge"):
            g.forbid("vertical_sides", "'per_edge' already places points on every edge")
            g.forbid("horizontal_sides", "'per_edge' already places points on every edge")
            n = g.integer("per_edge", minimum=1)
            nv = len(vertices)
            for i in range(nv):
                a, b = vertices[i], vertices[(i + 1) % nv]
                e = b - a
                normal = np.array([-e[1], e[0]]) / math.hypot(e[0], e[1])
                for k in range(n):
                    p = a + (k + 0.5) / n * e
                    out.append(_core.CandidatePoint(np.round(p, ROUND_DECIMALS), normal))
        else:
            if shape != "rectangle":
                for k in ("vertical_sides", "horizontal_sides"):
                    g.forbid(k, "only for a rectangle (use 'per_edge' for a polygon)")
            nv_ = g.integer("vertical_sides", 0, minimum=0)
            nh = g.integer("horizontal_sides", 0, minimum=0)
            if nv_ == 0 and nh == 0:
                r.fail(path, "expected a generator: 'vertical_sides = N', 'horizontal_sides = N' or 'per_edge = N' (N >= 1)")
            w, h = width / 2, height / 2
            if nv_:
                ys = [round(-h + (k + 0.5) * height / nv_, ROUND_DECIMALS) for k in range(nv_)]
                out += [_core.CandidatePoint(np.array([-w, y]), np.array([1.0, 0.0])) for y in ys]
                out += [_core.CandidatePoint(np.array([w, y]), np.array([-1.0, 0.0])) for y in ys]
            if nh:
                xs = [round(-w + (k + 0.5) * width / nh, ROUND_DECIMALS) for k in range(nh)]
                out += [_core.CandidatePoint(np.array([x, -h]), np.array([0.0, 1.0])) for x in xs]
                out += [_core.CandidatePoint(np.array([x, h]), np.array([0.0, -1.0])) for x in xs]
        g.finish()
        return out
    items = r.array(raw, path, what="an array of {point, normal} tables or a generator table", min_len=1)
    for i, c in enumerate(items):
        ct = _Table(r, c, f"{path}[{i}]")
        p = ct.vector("point", 2)
        n = ct.vector("normal", 2)
        if not np.hypot(n[0], n[1]) > 1e-12:
            r.fail(ct.at("normal"), "expected a non-zero vector (the inward normal)")
        ct.finish()
        out.append(_core.CandidatePoint(p, n))
    return out


def _polygon_inertia(v: np.ndarray, mass: float) -> np.ndarray:
    """Uniform lamina: inertia tensor about the object-frame origin."""
    x, y = v[:, 0], v[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2
    ixx = (cross * (y * y + y * yn + yn * yn)).sum() / 12  # ∫ y² dA
    iyy = (cross * (x * x + x * xn + xn * xn)).sum() / 12  # ∫ x² dA
    ixy = (cross * (x * yn + 2 * x * y + 2 * xn * yn + xn * y)).sum() / 24  # ∫ x y dA
    rho = mass / area
    return rho * np.array([[ixx, -ixy, 0.0], [-ixy, iyy, 0.0], [0.0, 0.0, ixx + iyy]])


def _object(r: _Reader, t: _Table) -> tuple[_core.Object, float]:
    shape_key = t.exactly_one("width", "vertices") if not t.has("shape") else None
    shape = t.string("shape", "rectangle" if shape_key in (None, "width") else "polygon", ("rectangle", "polygon"))
    width = height = 0.0
    if shape == "rectangle":
        t.forbid("vertices", "shape is 'rectangle' (give width and height)")
        width = t.number("width", positive=True)
        height = t.number("height", positive=True)
        vertices = np.array([[-width / 2, -height / 2], [width / 2, -height / 2], [width / 2, height / 2], [-width / 2, height / 2]])
    else:
        for k in ("width", "height"):
            t.forbid(k, "shape is 'polygon' (give vertices)")
        items = r.array(t.raw("vertices", expected="an array of [x, y] vertices"), t.at("vertices"),
                        what="an array of [x, y] vertices (convex, counter-clockwise)", min_len=3)
        vertices = np.array([r.vector(v, f"{t.at('vertices')}[{i}]", 2) for i, v in enumerate(items)])
        n = len(vertices)
        for i in range(n):
            e1 = vertices[(i + 1) % n] - vertices[i]
            e2 = vertices[(i + 2) % n] - vertices[(i + 1) % n]
            if e1[0] * e2[1] - e1[1] * e2[0] <= 0:
                r.fail(t.at("vertices"), f"expected a convex polygon listed counter-clockwise (fails at vertex {(i + 1) % n})")
    key = t.exactly_one("mass", "weight")
    g = t.number("g", DEFAULT_G, positive=True)
    if key == "mass":
        t.forbid("g", "'g' only turns a weight into a mass")
        mass = t.number("mass", positive=True)
    else:
        mass = t.number("weight", positive=True) / g
    friction = t.number("friction", non_negative=True)
    inertia_raw = t.raw("inertia", None)
    inertia = None
    if inertia_raw is not None:
        if isinstance(inertia_raw, (list, tuple)):
            inertia = r.matrix(inertia_raw, t.at("inertia"), 3, 3)
            if np.abs(inertia - inertia.T).max() > 1e-12 * (1 + np.abs(inertia).max()) or np.linalg.eigvalsh(inertia).min() <= 0:
                r.fail(t.at("inertia"), "expected a symmetric positive definite 3x3 matrix")
        else:
            izz = r.number(inertia_raw, t.at("inertia"), positive=True)
            inertia = np.diag([izz / 2, izz / 2, izz])
    candidates = _candidates(r, t, shape, width, height, vertices)
    t.finish()
    try:
        if shape == "rectangle" and inertia is None:
            obj = _core.rectangle_object(width, height, mass, friction, candidates)
        else:
            if inertia is None:
                inertia = _polygon_inertia(vertices, mass)
            obj = _core.Object(vertices, mass, inertia, friction, candidates)
    except ValueError as e:
        _rethrow(r, e, "")
    return obj, mass


def _workspace(r: _Reader, t: _Table) -> tuple[list, np.ndarray, Optional[np.ndarray], bool]:
    key = t.exactly_one("poses", "rotation", "translation")
    pivot = None
    grid = False
    if key == "poses":
        items = r.array(t.raw("poses"), t.at("poses"), what="an array of poses [x, y, theta]", min_len=1)
        poses = [_pose(r, p, f"{t.at('poses')}[{i}]") for i, p in enumerate(items)]
    elif key == "rotation":
        rt = t.table("rotation")
        pivot = rt.vector("about", 2)
        angles = r.values(rt.raw("angles", expected="an array of angles or a range {min, max, step}"), rt.at("angles"))
        rt.finish()
        poses = [_rotation_about(pivot, a) for a in angles]
    else:
        tt = t.table("translation")
        xs = r.values(tt.raw("x", expected="an array of x offsets or a range {min, max, step}"), tt.at("x"))
        ys = r.values(tt.raw("y", expected="an array of y offsets or a range {min, max, step}"), tt.at("y"))
        theta = tt.number("theta", 0.0)
        tt.finish()
        poses = [np.asarray(_core.planar_pose(dx, dy, theta), dtype=float) for dx in xs for dy in ys]
        grid = True
    ref = _pose(r, t.raw("reference_pose"), t.at("reference_pose")) if t.has("reference_pose") else np.eye(4)
    t.used.add("reference_pose")
    t.finish()
    return poses, ref, pivot, grid


def _accelerations(r: _Reader, t: _Table, poses: list, D: int) -> list:
    key = t.exactly_one("vertices", "rotation", "per_pose")
    if key == "vertices":
        items = r.array(t.raw("vertices"), t.at("vertices"), what=f"an array of {D}-vectors", min_len=1)
        verts = [r.vector(v, f"{t.at('vertices')}[{i}]", D) for i, v in enumerate(items)]
        out = [[v.copy() for v in verts] for _ in poses]
    elif key == "rotation":
        rt = t.table("rotation")
        about = rt.vector("about", 2)
        items = r.array(rt.raw("angular_accelerations", expected="an array of angular accelerations (rad/s²)"),
                        rt.at("angular_accelerations"), what="an array of angular accelerations (rad/s²)", min_len=1)
        alphas = [r.number(a, f"{rt.at('angular_accelerations')}[{i}]") for i, a in enumerate(items)]
        rt.finish()
        out = []
        for pose in poses:
            o = np.asarray(pose)[:2, 3]
            rr = o - about
            out.append([np.array([-alpha * rr[1], alpha * rr[0], alpha]) for alpha in alphas])
    else:
        lists = r.array(t.raw("per_pose"), t.at("per_pose"), what="an array (one per pose) of vertex arrays", min_len=1)
        if len(lists) != len(poses):
            r.fail(t.at("per_pose"), f"expected one vertex array per pose ({len(poses)}), got {len(lists)}")
        out = []
        for p, lst in enumerate(lists):
            path = f"{t.at('per_pose')}[{p}]"
            items = r.array(lst, path, what=f"an array of {D}-vectors", min_len=1)
            out.append([r.vector(v, f"{path}[{i}]", D) for i, v in enumerate(items)])
    t.finish()
    return out


def _wrenches(r: _Reader, t: _Table, poses: list, D: int, d: int, mass: float) -> list:
    key = t.exactly_one("vertices", "half_circle")
    common_g = t.vector("gravity", d, default=None)
    verts = []
    if key == "half_circle":
        ht = t.table("half_circle")
        radius = ht.number("radius", positive=True)
        count = ht.integer("count", minimum=2)
        ht.finish()
        for i in range(count):
            w = np.array([radius * math.cos(i * math.pi / (count - 1)), radius * math.sin(i * math.pi / (count - 1)), 0.0])
            verts.append((w, common_g))
    else:
        items = r.array(t.raw("vertices"), t.at("vertices"),
                        what=f"an array of {D}-vectors or of {{wrench, gravity}} tables", min_len=1)
        for i, v in enumerate(items):
            path = f"{t.at('vertices')}[{i}]"
            if isinstance(v, dict):
                vt = _Table(r, v, path)
                w = vt.vector("wrench", D)
                gv = vt.vector("gravity", d, default=None)
                vt.finish()
                verts.append((w, gv if gv is not None else common_g))
            else:
                verts.append((r.vector(v, path, D), common_g))
    t.finish()
    out = []
    for w, gv in verts:
        gravity = -w[:d] / mass if gv is None else gv
        out.append(_core.WrenchVertex(w, gravity))
    return [list(out) for _ in poses]


def _search(r: _Reader, t: _Table) -> _core.SearchSpace:
    key = t.exactly_one("bases", "base_x")
    if key == "bases":
        t.forbid("base_y", "'bases' lists the base positions")
        items = r.array(t.raw("bases"), t.at("bases"), what="an array of [x, y] base positions", min_len=1)
        bases = np.array([r.vector(b, f"{t.at('bases')}[{i}]", 2) for i, b in enumerate(items)])
        nx = ny = 0
    else:
        bx = r.values(t.raw("base_x"), t.at("base_x"))
        by = r.values(t.raw("base_y", expected="an array of y positions or a range {min, max, step}"), t.at("base_y"))
        bases = np.array([[x, y] for x in bx for y in by])
        nx, ny = len(bx), len(by)
    delta = t.number("enveloping_tolerance", 0.001, non_negative=True)
    touch = t.number("touch_tolerance", 1e-9, non_negative=True)
    t.finish()
    return _core.SearchSpace(bases, nx, ny, delta, touch)


_SOLVER_DEFAULTS = {"threads": 0, "epsilon": 1e-9, "exhaustive": False, "subsample": 0, "seed": 0}


def _solver(r: _Reader, t: Optional[_Table]) -> tuple[dict, _core.ConeModel]:
    if t is None:
        return dict(_SOLVER_DEFAULTS), _core.ConeModel(8, _core.ConeApproximation.INSCRIBED)
    opts = {
        "threads": t.integer("threads", 0, minimum=0),
        "epsilon": t.number("epsilon", 1e-9, non_negative=True),
        "exhaustive": t.boolean("exhaustive", False),
        "subsample": t.integer("subsample", 0, minimum=0),
        "seed": t.integer("seed", 0, minimum=0),
    }
    sides = t.integer("cone_sides", 8, minimum=3)
    approx = t.string("cone_approximation", "inscribed", ("inscribed", "circumscribed"))
    t.finish()
    a = _core.ConeApproximation.INSCRIBED if approx == "inscribed" else _core.ConeApproximation.CIRCUMSCRIBED
    return opts, _core.ConeModel(sides, a)


def _reference(r: _Reader, t: Optional[_Table], n_fingers: int, n_points: int) -> Optional[_core.Candidate]:
    if t is None:
        return None
    base = t.vector("base", 2)
    items = r.array(t.raw("points", expected=f"an array of {n_fingers} candidate point indices"), t.at("points"),
                    what="an array of candidate point indices")
    if len(items) != n_fingers:
        r.fail(t.at("points"), f"expected one candidate point index per finger ({n_fingers}), got {len(items)}")
    pts = []
    for i, p in enumerate(items):
        k = r.integer(p, f"{t.at('points')}[{i}]", minimum=0)
        if k >= n_points:
            r.fail(f"{t.at('points')}[{i}]", f"expected a candidate point index below {n_points}, got {k}")
        if k in pts:
            r.fail(f"{t.at('points')}[{i}]", f"expected distinct points (one per finger), got {k} twice")
        pts.append(k)
    t.finish()
    return _core.Candidate(base, pts)


_CORE_FIELD = re.compile(r"^([A-Za-z_][A-Za-z0-9_.\[\]]*): (.*)$", re.S)


def _rethrow(r: _Reader, e: ValueError, prefix: str):
    """A ValueError of the core, as a ScenarioError naming the file and the field."""
    m = _CORE_FIELD.match(str(e))
    if m:
        r.fail(_join(prefix, m.group(1)), m.group(2))
    r.fail(prefix or "(scenario)", str(e))


# ----------------------------------------------------------------------------------------------- entry points
def build_loaded(description: dict, source: str = "<description>", default_name: str = "scenario") -> LoadedScenario:
    """Check a description (the TOML structure as a dict) and build its scenario, with the file's extras."""
    r = _Reader(source)
    top = _Table(r, description, "")
    fmt = top.string("format", FORMAT)
    if fmt != FORMAT:
        r.fail("format", f"expected {FORMAT!r}, got {fmt!r}")
    name = top.string("name", default_name)
    if not name:
        r.fail("name", "expected a non-empty string")
    top.string("space", "planar", ("planar",))
    space = _core.Space.PLANAR
    D, d = 3, 2
    hand = _hand(r, top.table("hand"))
    obj, mass = _object(r, top.table("object"))
    if len(obj.candidates) < len(hand.fingers):
        r.fail("object.candidates", f"expected at least one candidate point per finger ({len(hand.fingers)}), got {len(obj.candidates)}")
    poses, ref_pose, pivot, grid = _workspace(r, top.table("workspace"))
    req = top.table("required")
    accelerations = _accelerations(r, req.table("accelerations"), poses, D)
    wrenches = _wrenches(r, req.table("wrenches"), poses, D, d, mass)
    req.finish()
    search = _search(r, top.table("search"))
    reference = _reference(r, top.table("reference", required=False), len(hand.fingers), len(obj.candidates))
    solver, cones = _solver(r, top.table("solver", required=False))
    top.finish()
    try:
        sets = _core.RequiredSets(accelerations, wrenches)
        scenario = _core.Scenario(name, space, hand, obj, poses, sets, search, cones=cones,
                                  reference_pose=ref_pose, reference=reference)
    except ValueError as e:
        _rethrow(r, e, "")
    return LoadedScenario(scenario, solver, description, source, pivot, grid)


def build(description: dict, source: str = "<description>") -> _core.Scenario:
    """The scenario of a description (a dict shaped like the TOML file)."""
    return build_loaded(description, source).scenario


def _parse_text(text: str, source: str) -> dict:
    try:
        return _toml.loads(text)
    except _toml.TOMLDecodeError as e:
        raise ScenarioError(source, "", f"not valid TOML: {e}") from None


def load_file(path) -> LoadedScenario:
    """A scenario file, with its solver options and drawing hints."""
    p = Path(path)
    source = str(path)
    try:
        text = p.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise ScenarioError(source, "", "no such file") from None
    except IsADirectoryError:
        raise ScenarioError(source, "", "is a directory, expected a TOML file") from None
    except UnicodeDecodeError as e:
        raise ScenarioError(source, "", f"not UTF-8 text ({e.reason} at byte {e.start})") from None
    except OSError as e:
        raise ScenarioError(source, "", f"cannot be read ({e.strerror})") from None
    return build_loaded(_parse_text(text, source), source, default_name=p.stem)


def load(path) -> _core.Scenario:
    """The validated Scenario of a TOML scenario file; raises ScenarioError naming the file and field."""
    return load_file(path).scenario


def loads(text: str, source: str = "<string>") -> _core.Scenario:
    """The validated Scenario of TOML text."""
    return build_loaded(_parse_text(text, source), source).scenario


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
        sub = _join(path, _key(k))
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
