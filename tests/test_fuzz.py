"""Property-based fuzzing (hypothesis) of the scenario loader and the command
line: structured mutations of the paper's two files, of the URDF-hand
scenario and of a small spatial scenario (types, magnitudes from 5e-324 to 1e308, huge integers, NaN/inf,
empty and long lists, unknown and missing fields, nesting) and random bytes.

Invariants: graspopt.load raises nothing but ScenarioError (or succeeds),
whose field is one the file has (or the table that lacks it); the command line
exits 0, 1 or 2 within a time bound, never a traceback or a signal, and its
exit-2 message names that field. `solve` (with `--refine` on the paper's
Case I over 3 x 3 bases; plain on the spatial scenario) on mutations of
those two exits 0, 1, 2 or 3 (stopped by --time-limit) likewise.

A fixed small budget runs in the normal test run; GRASPOPT_FUZZ_EXAMPLES=N
runs N examples per in-process property and N / 20 of the command line's (a
process each), with fresh random inputs (README, "Reliability").
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import graspopt  # noqa: E402
from conftest import tier_budget, urdf_case1_text  # noqa: E402
from graspopt.scenario_file import dump  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DATA = Path(__file__).resolve().parent / "data"
# The long tier's budget is the README's (its reliability section); GRASPOPT_FUZZ_EXAMPLES sets another.
LONG = int(os.environ.get("GRASPOPT_FUZZ_EXAMPLES", str(tier_budget(0, 400))))
pytestmark = pytest.mark.budget
CLI_TIMEOUT = 120  # seconds per command-line run: well beyond any load


def fuzz_settings(default: int, share: int = 1):
    """`default` examples, derandomized, in the normal run; GRASPOPT_FUZZ_EXAMPLES / share random ones
    otherwise (share > 1 for a property that starts a process per example)."""
    return settings(max_examples=max(default, LONG // share) if LONG else default, deadline=None,
                    derandomize=not LONG, database=None, suppress_health_check=list(HealthCheck))


# A small spatial scenario (docs/scenario-format.md, "Spatial scenarios"): the paper's fingers of links
# (one joint axis written out) at a 5 x 10 x 3 cm box, 8 explicit candidates, 4 bases, 3 poses, 5 wrenches:
# 224 candidates, solved in ~10 ms.
SPATIAL = """\
format = "graspopt-scenario/1"
name = "fuzz-spatial"
space = "spatial"

[hand.base]
spacing = 0.03

[[hand.fingers]]
name = "finger 1"
[[hand.fingers.links]]
length = 0.05
mass = 0.025
inertia = "rod"
lower = "pi/2"
upper = "pi"
[[hand.fingers.links]]
length = 0.05
mass = 0.025
inertia = "rod"
lower = "-pi"
upper = 0.0

[[hand.fingers]]
name = "finger 2"
[[hand.fingers.links]]
length = 0.05
mass = 0.025
inertia = "rod"
lower = 0.0
upper = "pi/2"
[[hand.fingers.links]]
length = 0.05
mass = 0.025
inertia = "rod"
axis = [0, 0, 1]
lower = 0.0
upper = "pi"

[object]
shape = "box"
size = [0.05, 0.10, 0.03]
mass = 0.408
friction = 0.5
candidates = [
  { point = [-0.025, -0.0175, 0.0], normal = [1.0, 0.0, 0.0] },
  { point = [-0.025, -0.0025, 0.0], normal = [1.0, 0.0, 0.0] },
  { point = [-0.025, 0.0125, 0.0], normal = [1.0, 0.0, 0.0] },
  { point = [-0.025, 0.0275, 0.0], normal = [1.0, 0.0, 0.0] },
  { point = [0.025, -0.0175, 0.0], normal = [-1.0, 0.0, 0.0] },
  { point = [0.025, -0.0025, 0.0], normal = [-1.0, 0.0, 0.0] },
  { point = [0.025, 0.0125, 0.0], normal = [-1.0, 0.0, 0.0] },
  { point = [0.025, 0.0275, 0.0], normal = [-1.0, 0.0, 0.0] },
]

[workspace.rotation]
axis = [0, 0, 1]
about = [-0.005, -0.065, 0.0]
angles = [-0.1, 0.0, 0.1]

[required.accelerations.rotation]
axis = [0, 0, 1]
about = [-0.005, -0.065, 0.0]
angular_accelerations = [0.5, -0.5]

[required.wrenches]
vertices = [
  { wrench = [4.0, 0.0, 0.0, 0.0, 0.0, 0.0], gravity = [-9.8, 0.0, 0.0] },
  { wrench = [2.8284271247461903, 2.8284271247461903, 0.0, 0.0, 0.0, 0.0], gravity = [-6.929646455628167, -6.929646455628167, 0.0] },
  { wrench = [0.0, 4.0, 0.0, 0.0, 0.0, 0.0], gravity = [0.0, -9.8, 0.0] },
  { wrench = [-2.8284271247461903, 2.8284271247461903, 0.0, 0.0, 0.0, 0.0], gravity = [6.929646455628167, -6.929646455628167, 0.0] },
  { wrench = [-4.0, 0.0, 0.0, 0.0, 0.0, 0.0], gravity = [9.8, 0.0, 0.0] },
]

[search]
bases = [[0.01, -0.065, 0.0], [0.005, -0.065, 0.0], [0.01, -0.07, 0.0], [0.0, -0.08, 0.0]]
enveloping_tolerance = 0.001
touch_tolerance = 1e-9

[solver]
threads = 1
cone_sides = 4
cone_approximation = "inscribed"
"""


def _small_case() -> str:
    """The paper's Case I on 3 x 3 bases around its optimum (test_cli.small_toml's): cheap to solve and refine."""
    d = tomllib.loads((REPO / "examples/paper-case1.toml").read_text())
    d["name"] = "small"
    d["search"]["base_x"] = {"min": 0.005, "max": 0.015, "step": 0.005}
    d["search"]["base_y"] = {"min": -0.07, "max": -0.06, "step": 0.005}
    return dump(d)


TEXTS = {
    "case1": (REPO / "examples/paper-case1.toml").read_text(),
    "case2": (REPO / "examples/paper-case2.toml").read_text(),
    "urdf": urdf_case1_text(),
    "spatial": SPATIAL,
}
BASES = {name: tomllib.loads(text) for name, text in TEXTS.items()}
# What the solve properties run: both solve fast (the paper's full cases would take seconds each).
SOLVE_BASES = {"spatial": BASES["spatial"], "small": tomllib.loads(_small_case())}

# ------------------------------------------------------------------------------------------ strategies
EXTREME = [0, -0.0, 1, -1, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, 1e-9, 0.5, 1e9, 1e154, 1e200, 1e308,
           -1e308, math.inf, -math.inf, math.nan, 2**31 - 1, 2**31, 2**32, 2**53 + 1, 2**63 - 1, -2**63, 2**63,
           2**64, 10**30, 10**400]
NASTY_STRINGS = ["", " ", "pi", "pi/2", "-pi", "2*pi/3", "pi/0", "1e999", "nan", "inf", "(" * 10000 + "pi" + ")" * 10000,
                 "-" * 10000 + "1", "pi*" * 5000 + "pi", "\x00", "rod", "rectangle", "planar", "spatial", "..", "/", "é"]
KEYS = st.from_regex(r"\A[a-z_]{1,12}\Z")

scalars = st.one_of(
    st.sampled_from(EXTREME),
    st.integers(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(),
    st.sampled_from(NASTY_STRINGS),
    st.text(max_size=12),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=5), st.dictionaries(KEYS, inner, max_size=4)),
    max_leaves=12,
)


def _paths(doc, prefix=()):
    """Every (container, key) path in a parsed TOML document."""
    items = doc.items() if isinstance(doc, dict) else enumerate(doc) if isinstance(doc, list) else ()
    for k, v in items:
        yield prefix + (k,)
        yield from _paths(v, prefix + (k,))


def _parent(doc, path):
    for k in path[:-1]:
        doc = doc[k]
    return doc


@st.composite
def mutated(draw, bases=BASES):
    """(base name, the mutated document)."""
    name = draw(st.sampled_from(sorted(bases)))
    doc = tomllib.loads(dump(bases[name]))  # a deep copy
    for _ in range(draw(st.integers(1, 4))):
        paths = list(_paths(doc))
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent, key = _parent(doc, path), path[-1]
        old = parent[key]
        op = draw(st.sampled_from(["replace", "replace", "scale", "delete", "unknown", "wrap", "resize", "nest"]))
        if op == "replace":
            parent[key] = draw(values)
        elif op == "scale" and isinstance(old, (int, float)) and not isinstance(old, bool):
            factor = draw(st.sampled_from([0, -1, 5e-324, 1e-300, 1e-9, 1e9, 1e300, 1e308, math.inf, math.nan]))
            parent[key] = old * factor if not isinstance(factor, int) else old * factor
        elif op == "delete":
            del parent[key]
        elif op == "unknown" and isinstance(old, dict):
            old[draw(KEYS)] = draw(values)
        elif op == "wrap":
            parent[key] = draw(st.sampled_from([[old], {"value": old}, [old, old]]))
        elif op == "resize" and isinstance(old, list):
            n = draw(st.sampled_from([0, 1, 2, 3, 100, 5000]))
            parent[key] = (old * (n // max(1, len(old)) + 1))[:n] if old else [0.0] * n
        elif op == "nest":
            deep = old
            for _ in range(draw(st.sampled_from([2, 30]))):
                deep = [deep]
            parent[key] = deep
        else:
            parent[key] = draw(values)
    return name, doc


@st.composite
def perturbed(draw, bases=SOLVE_BASES):
    """(base name, the document with one or two gentle changes that mostly still load: a number scaled or
    its sign flipped, a list item dropped or repeated): inputs that reach the solve and the refinement."""
    name = draw(st.sampled_from(sorted(bases)))
    doc = tomllib.loads(dump(bases[name]))
    for _ in range(draw(st.integers(1, 2))):
        paths = [p for p in _paths(doc) if isinstance(_parent(doc, p)[p[-1]], (int, float, list))
                 and not isinstance(_parent(doc, p)[p[-1]], bool)]
        path = draw(st.sampled_from(paths))
        parent, key = _parent(doc, path), path[-1]
        old = parent[key]
        if isinstance(old, list):
            if len(old) > 1 and draw(st.booleans()):
                del old[draw(st.integers(0, len(old) - 1))]
            elif old:
                old.insert(draw(st.integers(0, len(old))), draw(st.sampled_from(old)))
        else:
            factor = draw(st.sampled_from([-1.0, 0.0, 1e-3, 0.5, 0.9, 1.1, 2.0, 10.0, 1e3]))
            parent[key] = type(old)(old * factor) if isinstance(old, float) else int(old * factor)
    return name, doc


def _text(doc) -> str:
    try:
        return dump(doc)
    except TypeError:  # a value TOML cannot hold (dump refuses it): written as a string instead
        return dump({k: (v if isinstance(v, (dict, list, str, int, float, bool)) else str(v)) for k, v in doc.items()})


@st.composite
def corrupted_bytes(draw):
    """A paper file with random byte edits, or a pathological text."""
    kind = draw(st.sampled_from(["edits", "edits", "truncate", "deep"]))
    name = draw(st.sampled_from(sorted(BASES)))
    data = bytearray(TEXTS[name].encode())
    if kind == "truncate":
        return bytes(data[:draw(st.integers(0, len(data)))])
    if kind == "deep":
        n = draw(st.sampled_from([10, 1000, 100_000]))
        return draw(st.sampled_from([b"a = " + b"[" * n + b"]" * n, b"a = " + b"{b = " * n + b"1" + b"}" * n,
                                     b"[" + b"a." * n + b"b]\n", bytes(data) + b"\nx = " + b"[" * n]))
    for _ in range(draw(st.integers(1, 8))):
        i = draw(st.integers(0, len(data)))
        op = draw(st.sampled_from(["insert", "delete", "replace"]))
        byte = draw(st.one_of(st.integers(0, 255), st.sampled_from(list(b"[]{}=\"'#.,\n\\0123456789e-+"))))
        if op == "insert":
            data.insert(i, byte)
        elif i < len(data):
            if op == "delete":
                del data[i]
            else:
                data[i] = byte
    return bytes(data)


# ------------------------------------------------------------------------------------------ checks
_TOKEN = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def _field_in(doc, field: str) -> bool:
    """The dotted field exists in the document, or it is missing from a table that does."""
    tokens = [int(i) if i else k for k, i in _TOKEN.findall(field)]
    node = doc
    for n, t in enumerate(tokens):
        if isinstance(node, dict) and t in node or isinstance(node, list) and isinstance(t, int) and t < len(node):
            node = node[t]
        else:
            return n == len(tokens) - 1 and isinstance(node, (dict, list))
    return True


def _load_checked(path: Path, text: bytes):
    """graspopt.load on the file: a Scenario, or the ScenarioError (checked to name a field of the file)."""
    try:
        return graspopt.load(path), None
    except graspopt.ScenarioError as e:
        try:
            doc = tomllib.loads(text.decode("utf-8"))
        except (UnicodeDecodeError, tomllib.TOMLDecodeError, RecursionError):
            doc = None  # not TOML to Python either: the message is the parser's
        if doc is not None:
            assert e.field, f"a valid TOML file refused without naming a field: {e}"
            assert _field_in(doc, e.field), f"{e.field!r} is not a field of the file: {e}"
        return None, e


def _write(tmp: Path, data: bytes) -> Path:
    path = tmp / "case.toml"
    path.write_bytes(data)
    link = tmp / "planar_two_finger_hand.urdf"
    if not link.exists():
        link.write_bytes((DATA / "planar_two_finger_hand.urdf").read_bytes())
    return path


def run_cli(*args: str) -> subprocess.CompletedProcess:
    r = subprocess.run([sys.executable, "-m", "graspopt", *args], capture_output=True, text=True,
                       timeout=CLI_TIMEOUT, env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode in (0, 1, 2), (r.returncode, r.stderr[-2000:])
    assert "Traceback" not in r.stderr, r.stderr[-4000:]
    return r


# ------------------------------------------------------------------------------------------ properties
@fuzz_settings(60)
@given(mutated())
def test_load_mutated_documents(case):
    _, doc = case
    with tempfile.TemporaryDirectory() as tmp:
        text = _text(doc).encode()
        _load_checked(_write(Path(tmp), text), text)


@fuzz_settings(16)  # each corrupted Allegro file loads its URDF's meshes: ~1 s an example (the long tier: 400)
@given(corrupted_bytes())
def test_load_corrupted_bytes(data):
    with tempfile.TemporaryDirectory() as tmp:
        _load_checked(_write(Path(tmp), data), data)


@fuzz_settings(40)
@given(mutated())
def test_build_mutated_descriptions(case):
    """graspopt.build on the same documents as dicts (the binding's own conversion of Python values)."""
    _, doc = case
    try:
        graspopt.build(doc, base_dir=DATA)
    except graspopt.ScenarioError as e:
        assert e.field and _field_in(doc, e.field), e


@fuzz_settings(3, share=20)  # a process per example (~5 s each); the long tier runs 400 / 20
@given(st.one_of(mutated().map(lambda c: _text(c[1]).encode()), corrupted_bytes()))
def test_cli_validate_on_fuzzed_files(data):
    """The command line on the same inputs: exit 0 or 2, no traceback; exit 2 names the loader's field."""
    with tempfile.TemporaryDirectory() as tmp:
        path = _write(Path(tmp), data)
        scenario, error = _load_checked(path, data)
        r = run_cli("validate", str(path))
        assert r.returncode == (2 if error is not None else 0), (r.returncode, r.stderr)
        if error is not None and error.field:
            assert error.field in r.stderr, (error.field, r.stderr)


@pytest.mark.parametrize("name", sorted(BASES))
def test_cli_validate_accepts_the_unmutated_files(tmp_path, name):
    path = _write(tmp_path, TEXTS[name].encode())
    r = run_cli("validate", str(path))
    assert r.returncode == 0, r.stderr
    assert f"{graspopt.load(path).candidate_count:,} candidates" in r.stdout


def run_solve(path: Path, out: Path, refine: bool) -> subprocess.CompletedProcess:
    args = ["solve", str(path), "--out", str(out), "--no-figures", "--quiet", "--time-limit", "30"]
    r = subprocess.run([sys.executable, "-m", "graspopt", *args, *(["--refine"] if refine else [])],
                       capture_output=True, text=True, timeout=CLI_TIMEOUT, env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode in (0, 1, 2, 3), (r.returncode, r.stderr[-2000:])
    assert "Traceback" not in r.stderr, r.stderr[-4000:]
    return r


@pytest.mark.parametrize("name", sorted(SOLVE_BASES))
def test_cli_solves_the_unmutated_solve_bases(tmp_path, name):
    path = _write(tmp_path, dump(SOLVE_BASES[name]).encode())
    r = run_solve(path, tmp_path / "out", refine=name == "small")
    assert r.returncode == 0, r.stderr
    data = json.loads((tmp_path / "out" / "result.json").read_text())
    assert data["status"] == "optimal"
    assert ("refined" in data) == (name == "small")


@fuzz_settings(25)
@given(st.one_of(mutated(SOLVE_BASES), perturbed()))
def test_load_mutated_solve_bases(case):
    _, doc = case
    with tempfile.TemporaryDirectory() as tmp:
        text = _text(doc).encode()
        _load_checked(_write(Path(tmp), text), text)


@fuzz_settings(6, share=20)
@given(st.one_of(mutated(SOLVE_BASES), perturbed()))
def test_cli_solve_on_fuzzed_spatial_and_refined_files(case):
    """`solve` (--refine on the planar one) on mutated files: exit 2 exactly when the loader refuses the
    file, naming its field; otherwise 0 (a result), 1 (infeasible) or 3 (stopped), never a traceback."""
    name, doc = case
    with tempfile.TemporaryDirectory() as tmp:
        data = _text(doc).encode()
        path = _write(Path(tmp), data)
        scenario, error = _load_checked(path, data)
        r = run_solve(path, Path(tmp) / "out", refine=name == "small")
        if error is not None:
            assert r.returncode == 2, (r.returncode, r.stderr)
            if error.field:
                assert error.field in r.stderr, (error.field, r.stderr)
        elif r.returncode == 2:  # a limit checked before the search (e.g. --max-candidates): a message, no field
            assert r.stderr.strip(), r
