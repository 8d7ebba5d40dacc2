"""Fuzzing the counts a scenario implies (issue 24): every generator of the format with a huge count or a tiny
spacing, alone or two at once, read by `graspopt validate` in a process limited to 2 GiB of address space.

Each count (half circle, gravity cap, candidate generators, cylinder sides, ranges of poses and bases,
cone sides) once took memory in proportion before any limit was checked (a MemoryError traceback, or a
load of minutes). Invariants: exit 0 or 2 within the timeout, never a traceback or a signal; an exit-2
message names a field of the file. A fixed sample runs in the default tier; the long tier runs the README's
budget (GRASPOPT_FUZZ_EXAMPLES / 20 processes) and every field at both ends of its values."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from conftest import tier_budget  # noqa: E402
from graspopt.scenario_file import dump  # noqa: E402
from test_fuzz import SPATIAL, _field_in  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.budget
LONG = int(os.environ.get("GRASPOPT_FUZZ_EXAMPLES", str(tier_budget(0, 400))))
MEMORY = 2 * 2**30
TIMEOUT = 60

COUNTS = [10**6, 10**7, 10**7 + 1, 2**31 - 1, 2**31, 2**63 - 1]
SPACINGS = [1e-300, 1e-20, 1e-12, 1e-9, 1e-7, 1e-5]
STEPS = [1e-300, 1e-12, 1e-9, 4e-7, 1e-6]


def _planar():
    return tomllib.loads((REPO / "examples/paper-case1.toml").read_text())


def _spatial(shape: str):
    d = tomllib.loads(SPATIAL)
    if shape == "cylinder":
        d["object"] = {"shape": "cylinder", "radius": 0.03, "height": 0.1, "sides": 32, "mass": 0.3, "friction": 0.5,
                       "candidates": {"around": 8, "along": 3, "cap_spacing": 0.01}}
    elif shape == "polyhedron":
        d["object"] = {"shape": "polyhedron", "mass": 0.3, "friction": 0.5, "candidates": {"spacing": 0.01},
                       "vertices": [[x, y, z] for x in (-0.03, 0.03) for y in (-0.05, 0.05) for z in (-0.02, 0.02)]}
    elif shape == "mesh":
        d["object"] = {"shape": "mesh", "file": str(REPO / "examples/mug.obj"), "mass": 0.3, "friction": 0.5,
                       "candidates": {"spacing": 0.01}}
    else:
        d["object"]["candidates"] = {"per_side": 3}
    d["required"]["wrenches"] = {"gravity_cap": {"count": 3, "cap_angle": 0.2}}
    return d


# (base, path to the field, values): every count and spacing the format has.
FIELDS = [
    ("planar", ("required", "wrenches", "half_circle", "count"), COUNTS),
    ("planar", ("object", "candidates", "vertical_sides"), COUNTS),
    ("planar", ("object", "candidates", "horizontal_sides"), COUNTS),
    ("planar", ("workspace", "rotation", "angles"), [{"min": -0.2, "max": 0.2, "step": s} for s in STEPS]),
    ("planar", ("search", "base_x"), [{"min": -0.05, "max": 0.05, "step": s} for s in STEPS]),
    ("planar", ("required", "accelerations", "rotation", "angular_accelerations"), [[0.5] * n for n in (10**5, 10**6)]),
    ("box", ("required", "wrenches", "gravity_cap", "count"), COUNTS),
    ("box", ("object", "candidates", "per_side"), COUNTS),
    ("box", ("solver", "cone_sides"), [1025, 2**31 - 1, 2**63 - 1]),
    ("box", ("workspace", "rotation", "angles"), [{"min": -0.1, "max": 0.1, "step": s} for s in STEPS]),
    ("cylinder", ("object", "sides"), COUNTS),
    ("cylinder", ("object", "candidates", "around"), COUNTS),
    ("cylinder", ("object", "candidates", "along"), COUNTS),
    ("cylinder", ("object", "candidates", "cap_spacing"), SPACINGS),
    ("polyhedron", ("object", "candidates", "spacing"), SPACINGS),
    ("mesh", ("object", "candidates", "spacing"), SPACINGS),
]


def _base(name: str) -> dict:
    return _planar() if name == "planar" else _spatial(name)


def _set(doc: dict, path: tuple, value) -> None:
    for k in path[:-1]:
        doc = doc.setdefault(k, {})
    doc[path[-1]] = value


@st.composite
def huge_counts(draw):
    """A base scenario with one or two of its counts or spacings made huge or tiny."""
    base = draw(st.sampled_from(sorted({b for b, _, _ in FIELDS})))
    doc = _base(base)
    fields = [f for f in FIELDS if f[0] == base]
    for _, path, choices in draw(st.lists(st.sampled_from(fields), min_size=1, max_size=2, unique_by=lambda f: f[1])):
        _set(doc, path, draw(st.sampled_from(choices)))
    return doc


def _limited():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def validate(doc: dict) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "counts.toml"
        path.write_text(dump(doc))
        return subprocess.run([sys.executable, "-m", "graspopt", "validate", str(path)], capture_output=True,
                              text=True, timeout=TIMEOUT, preexec_fn=_limited)


@pytest.mark.parametrize("base", ["planar", "box", "cylinder", "polyhedron", "mesh"])
def test_the_bases_are_valid(base):
    r = validate(_base(base))
    assert r.returncode == 0, r.stderr


@settings(max_examples=max(6, LONG // 20) if LONG else 6, deadline=None, derandomize=not LONG, database=None,
          suppress_health_check=list(HealthCheck))
@given(huge_counts())
def test_huge_counts_are_refused_or_loaded_in_bounded_memory(doc):
    r = validate(doc)
    assert r.returncode in (0, 2), (r.returncode, r.stderr[-2000:])
    assert "Traceback" not in r.stderr and "MemoryError" not in r.stderr, r.stderr[-3000:]
    if r.returncode == 2:
        field = r.stderr.split(": ")[3] if r.stderr.count(": ") >= 4 else ""
        assert field and _field_in(doc, field), r.stderr


@pytest.mark.long
@pytest.mark.parametrize("base, path, value", [(b, p, v) for b, p, vs in FIELDS for v in vs[:1] + vs[-1:]])
def test_each_field_at_its_extremes(base, path, value):
    """Every field at the first and last of its values (the sample above draws among them at random; the long
    tier runs them all)."""
    doc = _base(base)
    _set(doc, path, value)
    r = validate(doc)
    assert r.returncode in (0, 2) and "Traceback" not in r.stderr, (r.returncode, r.stderr[-2000:])
