"""The compiled module's type stubs (python/graspopt/_core.pyi, issue 26): committed, installed with the
package beside `py.typed`, and the same as what pybind11-stubgen makes of the module built now, so that an
editor's completions and a type checker's verdicts are the bindings' own. After changing the bindings:
`bash scripts/make-stubs.sh`."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import graspopt._core as core

REPO = Path(__file__).resolve().parents[1]
COMMITTED = REPO / "python" / "graspopt" / "_core.pyi"


def _public_names():
    return sorted(n for n in dir(core) if not n.startswith("_"))


def test_the_stubs_name_every_public_member_of_the_module():
    tree = ast.parse(COMMITTED.read_text())
    defined = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    defined |= {t.id for n in tree.body if isinstance(n, (ast.Assign, ast.AnnAssign))
                for t in (n.targets if isinstance(n, ast.Assign) else [n.target]) if isinstance(t, ast.Name)}
    missing = [n for n in _public_names() if n not in defined]
    assert not missing, f"not in _core.pyi (run scripts/make-stubs.sh): {missing}"


def test_the_stubs_are_what_the_built_module_gives(tmp_path):
    pytest.importorskip("pybind11_stubgen")
    run = subprocess.run(["bash", str(REPO / "scripts" / "make-stubs.sh"), str(tmp_path)], capture_output=True,
                         text=True, env={"PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"})
    assert run.returncode == 0, run.stderr
    fresh = (tmp_path / "graspopt" / "_core.pyi").read_text()
    assert fresh == COMMITTED.read_text(), "python/graspopt/_core.pyi is stale: run bash scripts/make-stubs.sh"


def test_the_stubs_and_the_marker_are_installed_with_the_package():
    installed = Path(core.__file__).parent
    assert (installed / "py.typed").is_file()
    assert (installed / "_core.pyi").is_file()
